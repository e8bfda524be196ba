// Dynamic dealing of independent tasks over the MPI ranks: rank 0 hands out task indices one at a time to the
// ranks as they ask (MPI point-to-point), so a rank that drew cheap tasks simply draws more, and works through the
// same queue itself in a second thread; every result comes back to rank 0's main thread. A rank that fails (an
// error, SIGINT or SIGTERM) tells rank 0, which stops dealing and tells every rank to stop with that exit code.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

namespace phongcl {

struct DealtTasks {
  std::size_t count = 0;
  // On every rank before its first task (rank 0: in its render thread); may throw.
  std::function<void()> begin;
  // Task `task` on whichever rank drew it (rank 0: in its render thread): appends its result to `result`.
  std::function<void(std::size_t task, std::vector<char>& result)> run;
  // Rank 0's main thread, once per task in the order the results arrive.
  std::function<void(std::size_t task, int rank, const char* result, std::size_t bytes)> on_result;
};

// Collective over MPI_COMM_WORLD. Returns when every task is done and every rank has been told to stop; on a failure
// rank 0 throws that rank's error (a RankError for another rank's) and the others ReportedByRankZero.
void deal_tasks(const DealtTasks& tasks);

}  // namespace phongcl
