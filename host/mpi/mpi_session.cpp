// MPI start-up, rank and size, and the settling of set-up failures (mpi/mpi_session.h).
#include "mpi/mpi_session.h"

#include <cstdio>
#include <cstdlib>
#include <vector>

#if PHONGCL_HAVE_MPI
#include <mpi.h>
#endif

namespace phongcl {
namespace {
int g_rank = 0, g_size = 1;
bool g_pending = false;  // a distributed command is in its set-up: failures settle before anyone prints

#if PHONGCL_HAVE_MPI
bool g_initialised = false;

// Open MPI's mpirun (OMPI_COMM_WORLD_SIZE), PMIx launchers such as srun --mpi=pmix (PMIX_RANK) and MPICH's Hydra
// (PMI_RANK) name the process's rank in its environment; without one, MPI is not started at all.
bool started_by_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

struct Failure {
  int code = 0, rank = 0;
  std::string message;
};

// Collective: every rank's code; the first failing rank's code and message reach every rank.
std::optional<Failure> settle(int code, const std::string& message) {
  g_pending = false;
  std::vector<int> codes(g_size);
  MPI_Allgather(&code, 1, MPI_INT, codes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int first = -1;
  for (int r = 0; r < g_size && first < 0; ++r)
    if (codes[r] != 0) first = r;
  if (first < 0) return std::nullopt;
  int length = g_rank == first ? static_cast<int>(message.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::string text = g_rank == first ? message : std::string(length, '\0');
  MPI_Bcast(text.data(), length, MPI_CHAR, first, MPI_COMM_WORLD);
  return Failure{codes[first], first, text};
}
#endif
}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
#if PHONGCL_HAVE_MPI
  if (!started_by_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  // Rank 0 renders in a second thread beside its MPI thread (mpi/task_dealer.h): funneled is all it needs.
  if (provided < MPI_THREAD_FUNNELED && g_size > 1) {
    if (g_rank == 0) std::fprintf(stderr, "phongcl: the MPI library gives no MPI_THREAD_FUNNELED support\n");
    MPI_Abort(MPI_COMM_WORLD, exit_internal);
  }
#else
  (void)argc;
  (void)argv;
#endif
}

MpiSession::~MpiSession() {
#if PHONGCL_HAVE_MPI
  if (g_initialised) MPI_Finalize();
#endif
}

int mpi_rank() {
  return g_rank;
}
int mpi_size() {
  return g_size;
}
bool mpi_distributed() {
  return g_size > 1;
}

void mark_setup_pending() {
  g_pending = mpi_distributed();
}

void settle_setup() {
#if PHONGCL_HAVE_MPI
  if (!g_pending) return;
  if (const auto f = settle(0, "")) {
    if (g_rank == 0) throw RankError(f->rank, f->code, f->message);
    throw ReportedByRankZero(f->code);
  }
#endif
}

int report_failure(const std::exception& e, int code, const char* prefix) {
#if PHONGCL_HAVE_MPI
  if (g_pending) {
    // This rank failed in set-up; the others fail here too or in settle_setup.
    const auto f = settle(code == 0 ? exit_internal : code, std::string(prefix) + e.what());
    if (g_rank == 0)
      std::fprintf(stderr, "phongcl: %s%s\n", f->rank == 0 ? "" : ("rank " + std::to_string(f->rank) + ": ").c_str(),
                   f->message.c_str());
    return f->code;
  }
  if (dynamic_cast<const ReportedByRankZero*>(&e)) return code;
  if (mpi_distributed() && g_rank != 0) {
    std::fprintf(stderr, "phongcl: rank %d: %s%s\n", g_rank, prefix, e.what());
    return code;
  }
#endif
  std::fprintf(stderr, "phongcl: %s%s\n", prefix, e.what());
  return code;
}

}  // namespace phongcl
