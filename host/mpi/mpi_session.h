// The MPI side of a process that mpirun (or another MPI launcher) started: its rank and the size of the world, and
// how the ranks of a distributed command (render, sweep) agree on failures so that every rank exits with one code
// and only rank 0 prints the message. Without MPI in the build, or when no launcher started the process, it is rank
// 0 of 1 and nothing here talks to anyone: phongcl behaves exactly as without MPI.
#pragma once
#include <exception>
#include <optional>
#include <string>

#include "core/error.h"

namespace phongcl {

// MPI_Init_thread (funneled: only the main thread calls MPI) in main() when a launcher started the process,
// MPI_Finalize at its end.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

int mpi_rank();
int mpi_size();
// More than one rank: render and sweep deal their work out.
bool mpi_distributed();
// Rank 0 writes images, tables and statistics; the other ranks only render.
inline bool writes_output() {
  return mpi_rank() == 0;
}

// A distributed command's set-up (argument checks, scene, device, kernels) fails on its own on each rank. From
// mark_setup_pending (when a distributed subcommand's arguments are parsed) to settle_setup, a failing rank does not
// print: main's report_failure first settles with the others.
void mark_setup_pending();
// Every rank calls this once at the end of set-up, the successful ones here (collective): if any rank failed, rank 0
// throws the first failing rank's error and the others an error of the same code that rank 0 reports. Does nothing
// outside MPI or when already settled.
void settle_setup();

// The error a rank throws when rank 0 prints the message (set-up failures, stops dealt out by rank 0).
class ReportedByRankZero : public Error {
 public:
  explicit ReportedByRankZero(int code) : Error(""), code_(code) {}
  int exit_code() const override { return code_; }

 private:
  int code_;
};

// A failure on another rank, reported by rank 0 with that rank's message and code.
class RankError : public Error {
 public:
  RankError(int rank, int code, const std::string& message)
      : Error("rank " + std::to_string(rank) + ": " + message), code_(code) {}
  int exit_code() const override { return code_; }

 private:
  int code_;
};

// main()'s catch: prints "phongcl: PREFIX MESSAGE" on stderr (under MPI: settling first when set-up is pending, then
// only on rank 0, or for a failure no other rank reports) and returns the exit code.
int report_failure(const std::exception& e, int code, const char* prefix = "");

}  // namespace phongcl
