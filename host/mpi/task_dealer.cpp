// Rank 0's dealer and the other ranks' task loop (mpi/task_dealer.h).
#include "mpi/task_dealer.h"

#include <chrono>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "core/error.h"
#include "core/interrupt.h"
#include "mpi/mpi_session.h"

#if PHONGCL_HAVE_MPI
#include <mpi.h>
#endif

namespace phongcl {

#if PHONGCL_HAVE_MPI
namespace {

// Messages: a rank asks with READY (its first), RESULT (the task index, then its result) or FAIL (exit code, then
// message); rank 0 answers each READY or RESULT with TASK (an index) or STOP (an exit code, 0 when all is done).
enum Tag : int { tag_ready = 1, tag_result, tag_fail, tag_task, tag_stop };

// Blocking MPI calls spin a core while they wait; with several ranks on one machine that would take the cores from
// the renders, so waiting polls with short sleeps (a band takes far longer than the latency this adds).
void nap() {
  std::this_thread::sleep_for(std::chrono::microseconds(200));
}

MPI_Status wait_for_message(int source) {
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    nap();
  }
}

std::vector<char> receive(const MPI_Status& st) {
  int bytes = 0;
  MPI_Get_count(&st, MPI_BYTE, &bytes);
  std::vector<char> data(static_cast<std::size_t>(bytes));
  MPI_Recv(data.data(), bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return data;
}

void send(int dest, int tag, const void* data, std::size_t bytes) {
  MPI_Send(data, static_cast<int>(bytes), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::vector<char> fail_message(int code, const std::string& message) {
  std::vector<char> m(sizeof(int) + message.size());
  std::memcpy(m.data(), &code, sizeof(int));
  std::memcpy(m.data() + sizeof(int), message.data(), message.size());
  return m;
}

// The code and message of the exception being handled.
std::pair<int, std::string> current_failure() {
  try {
    throw;
  } catch (const Error& e) {
    return {e.exit_code(), e.what()};
  } catch (const std::exception& e) {
    return {exit_internal, std::string("internal error: ") + e.what()};
  }
}

void deal_as_rank_zero(const DealtTasks& t) {
  std::mutex m;
  std::size_t next = 0;
  bool stop = false, local_done = false;
  std::deque<std::pair<std::size_t, std::vector<char>>> local_results;
  std::exception_ptr local_error;
  auto take = [&]() -> std::optional<std::size_t> {
    std::lock_guard lock(m);
    if (stop || next >= t.count) return std::nullopt;
    return next++;
  };
  std::thread local([&] {
    try {
      if (t.begin) t.begin();
      while (const auto task = take()) {
        std::vector<char> result;
        t.run(*task, result);
        std::lock_guard lock(m);
        local_results.emplace_back(*task, std::move(result));
      }
    } catch (...) {
      std::lock_guard lock(m);
      local_error = std::current_exception();
    }
    std::lock_guard lock(m);
    local_done = true;
  });

  std::exception_ptr failure;  // the first failure, local or remote
  int failure_code = 0;
  int workers = mpi_size() - 1;  // ranks not yet told to stop
  auto fail = [&](std::exception_ptr e, int code) {
    if (failure) return;
    failure = std::move(e);
    failure_code = code;
    std::lock_guard lock(m);
    stop = true;
  };
  auto answer = [&](int rank) {
    const auto task = failure ? std::nullopt : take();
    if (task) {
      const std::uint64_t index = *task;
      send(rank, tag_task, &index, sizeof index);
    } else {
      send(rank, tag_stop, &failure_code, sizeof failure_code);
      --workers;
    }
  };
  auto deal = [&] {
    for (;;) {
      std::deque<std::pair<std::size_t, std::vector<char>>> results;
      bool done = false;
      std::exception_ptr error;
      {
        std::lock_guard lock(m);
        results.swap(local_results);
        done = local_done;
        error = local_error;
      }
      for (auto& [task, r] : results) t.on_result(task, 0, r.data(), r.size());
      if (error && !failure) {
        int code = exit_internal;
        try {
          std::rethrow_exception(error);
        } catch (const Error& e) {
          code = e.exit_code();
        } catch (...) {
        }
        fail(error, code);
      }
      if (interrupted()) fail(std::make_exception_ptr(Interrupted()), Interrupted().exit_code());
      if (done && workers == 0) break;
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) {
        nap();
        continue;
      }
      const std::vector<char> msg = receive(st);
      if (st.MPI_TAG == tag_fail) {
        int code = exit_internal;
        std::memcpy(&code, msg.data(), sizeof(int));
        fail(std::make_exception_ptr(RankError(st.MPI_SOURCE, code, std::string(msg.begin() + sizeof(int), msg.end()))),
             code);
        answer(st.MPI_SOURCE);
        continue;
      }
      if (st.MPI_TAG == tag_result) {
        std::uint64_t task = 0;
        std::memcpy(&task, msg.data(), sizeof task);
        t.on_result(task, st.MPI_SOURCE, msg.data() + sizeof task, msg.size() - sizeof task);
      }
      answer(st.MPI_SOURCE);
    }
  };
  try {
    deal();
  } catch (...) {
    // A broken invariant here (MPI errors abort): stop the render thread before the error leaves.
    {
      std::lock_guard lock(m);
      stop = true;
    }
    local.join();
    throw;
  }
  local.join();
  if (failure) std::rethrow_exception(failure);
}

void work_as_rank(const DealtTasks& t) {
  bool failed = false;
  try {
    if (t.begin) t.begin();
    send(0, tag_ready, nullptr, 0);
  } catch (...) {
    const auto [code, message] = current_failure();
    const auto m = fail_message(code, message);
    send(0, tag_fail, m.data(), m.size());
    failed = true;
  }
  std::vector<char> result;
  for (;;) {
    const MPI_Status st = wait_for_message(0);
    const std::vector<char> msg = receive(st);
    if (st.MPI_TAG == tag_stop) {
      int code = 0;
      std::memcpy(&code, msg.data(), sizeof code);
      if (code != 0) throw ReportedByRankZero(code);
      PHONGCL_CHECK(!failed, "deal_tasks: a failed rank was told that all went well");
      return;
    }
    std::uint64_t task = 0;
    std::memcpy(&task, msg.data(), sizeof task);
    try {
      throw_if_interrupted();
      result.resize(sizeof task);
      std::memcpy(result.data(), &task, sizeof task);
      t.run(task, result);
      send(0, tag_result, result.data(), result.size());
    } catch (...) {
      const auto [code, message] = current_failure();
      const auto m = fail_message(code, message);
      send(0, tag_fail, m.data(), m.size());
      failed = true;
    }
  }
}

}  // namespace

void deal_tasks(const DealtTasks& t) {
  if (mpi_rank() == 0)
    deal_as_rank_zero(t);
  else
    work_as_rank(t);
}

#else

void deal_tasks(const DealtTasks& t) {
  // One process: every task here, in order.
  if (t.begin) t.begin();
  std::vector<char> result;
  for (std::size_t i = 0; i < t.count; ++i) {
    throw_if_interrupted();
    result.clear();
    t.run(i, result);
    t.on_result(i, 0, result.data(), result.size());
  }
}

#endif

}  // namespace phongcl
