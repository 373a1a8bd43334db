#include "scheduler/mpi_farm.hpp"

#include "catalog/writer_lock.hpp"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <future>
#include <iostream>
#include <list>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "scheduler/lap_clock.hpp"
#include "scheduler/progress.hpp"
#include "scheduler/task_runner.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm::mpi {

using nlohmann::json;

namespace {

// Message tags. Workers ask (ready), rank 0 answers each ask with work or done.
enum Tag : int {
  kReady = 1,       // worker -> 0: a compute thread wants work; {"host"}
  kWork = 2,        // 0 -> worker: {"kind": "packing"|"task", ...} (+ checkpoint bytes)
  kDone = 3,        // 0 -> worker: nothing more for that thread
  kResult = 4,      // worker -> 0: the result of one work item
  kCheckpoint = 5,  // worker -> 0: {"task", "time"} + bytes
  kStop = 6,        // either way: stop (a signal reached this rank)
  kBye = 7,         // worker -> 0: all its threads are done, every result sent
};

void sleep_briefly() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

struct Message {
  int source = 0, tag = 0;
  json header;
  std::string payload;
};

// Non-blocking sends whose buffers live until MPI is done with them: no two
// ranks can deadlock sending large messages to each other.
class Outbox {
 public:
  void send(int dest, int tag, const json& header, const std::string& payload = {}) {
    std::string& b = pending_.emplace_back().buffer;
    b = header.dump();
    b.push_back('\0');  // JSON text never holds a raw NUL
    b += payload;
    MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &pending_.back().request);
  }
  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }
  bool empty() const { return pending_.empty(); }
  void drain() {
    for (progress(); !empty(); progress()) sleep_briefly();
  }

 private:
  struct Pending {
    std::string buffer;
    MPI_Request request;
  };
  std::list<Pending> pending_;  // stable addresses
};

std::optional<Message> poll(int source = MPI_ANY_SOURCE, int tag = MPI_ANY_TAG) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  std::string b(static_cast<std::size_t>(count), '\0');
  MPI_Recv(b.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  Message m;
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  const auto nul = b.find('\0');
  m.header = json::parse(b.substr(0, nul));
  if (nul != std::string::npos) m.payload = b.substr(nul + 1);
  return m;
}

json task_header(const TaskRecord& t) {
  return {{"id", t.id},         {"hash", t.hash},   {"params", t.params}, {"protocol", t.protocol},
          {"packing_hash", t.packing_hash}, {"phi", t.phi}, {"sigma", t.sigma}, {"mu", t.mu}, {"seed", t.seed}};
}

TaskRecord task_from_header(const json& h) {
  TaskRecord t;
  t.id = h["id"];
  t.hash = h["hash"];
  t.params = h["params"];
  t.protocol = h["protocol"];
  t.packing_hash = h["packing_hash"];
  t.phi = h["phi"];
  t.sigma = h["sigma"];
  t.mu = h["mu"];
  t.seed = h["seed"];
  return t;
}

// ---- rank 0 -----------------------------------------------------------------

class Coordinator {
 public:
  Coordinator(const Session& s, const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o)
      : session_(s), spec_(spec), catalog_(catalog), o_(o) {}

  FarmReport run() {
    const FarmPlan plan = plan_farm(spec_, catalog_, o_);
    report_.dV = plan.dV;
    report_.new_tasks = plan.new_tasks;
    load(plan);
    adaptive_ = spec_.adaptive.has_value();
    Progress progress("tasks", report_.total, o_.progress, o_.progress_interval);

    int byes = 0;
    while (byes < session_.size() - 1) {
      outbox_.progress();
      if (!stopping_ && o_.stop && o_.stop->load()) begin_stop();
      auto m = poll();
      if (!m) {
        sleep_briefly();
        continue;
      }
      switch (m->tag) {
        case kReady: asking_.push_back({m->source, m->header.value("host", std::string())}); break;
        case kResult:
          on_result(*m);
          progress.update(report_.done, report_.failed);
          break;
        case kCheckpoint:
          catalog_.store_checkpoint(m->header["task"].get<std::int64_t>(), m->payload, m->header["time"].get<double>(),
                                    m->header.value("seconds", 0.0));
          break;
        case kStop: begin_stop(); break;
        case kBye:
          ++byes;
          gone_.insert(m->source);
          break;
        default: throw std::runtime_error("MPI: unexpected message tag " + std::to_string(m->tag));
      }
      serve();
    }
    outbox_.drain();
    for (std::size_t k = 0; k < todo_.size(); ++k)
      if (!given_[k]) ++report_.skipped;
    report_.stopped = stopping_;
    return report_;
  }

 private:
  struct Asker {
    int rank;
    std::string host;
  };

  // The tasks (and packings) of a plan to hand out: the campaign's, or an
  // adaptive round's.
  void load(const FarmPlan& plan) {
    report_.total += static_cast<int>(plan.todo.size());
    todo_ = plan.todo;
    packing_params_ = plan.packing_params;
    packings_to_give_.assign(plan.missing_packings.begin(), plan.missing_packings.end());
    const std::set<std::string> missing(plan.missing_packings.begin(), plan.missing_packings.end());
    for (const auto& t : todo_)
      if (!missing.count(t.packing_hash)) packing_ready_.insert(t.packing_hash);
    given_.assign(todo_.size(), false);
    first_open_ = 0;
  }

  // Everything given: an adaptive campaign proposes its next round once the
  // results of this one are all in (rank 0 decides, from the catalog).
  bool next_round_loaded() {
    if (!adaptive_ || stopping_ || outstanding_ > 0) return false;
    auto plan = add_next_round(spec_, catalog_, o_, report_.dV, report_);
    if (!plan) {
      adaptive_ = false;
      return false;
    }
    load(*plan);
    return true;
  }

  void begin_stop() {
    if (stopping_) return;
    stopping_ = true;
    for (int r = 1; r < session_.size(); ++r)  // not to workers already gone: nobody would receive it
      if (!gone_.count(r)) outbox_.send(r, kStop, json::object());
  }

  // Answers the waiting asks in order while there is something to answer.
  void serve() {
    while (!asking_.empty()) {
      const Asker a = asking_.front();
      if (stopping_) {
        outbox_.send(a.rank, kDone, json::object());
      } else if (!packings_to_give_.empty()) {
        const std::string hash = packings_to_give_.front();
        packings_to_give_.pop_front();
        ++outstanding_;
        outbox_.send(a.rank, kWork, {{"kind", "packing"}, {"hash", hash}, {"params", packing_params_.at(hash)}});
      } else if (auto k = next_task()) {
        const TaskRecord& t = todo_[*k];
        given_[*k] = true;
        ++outstanding_;
        catalog_.start(t.id, a.host);
        const auto packing = catalog_.packing(t.packing_hash);
        const auto cp = catalog_.checkpoint(t.id);
        json h = task_header(t);
        h["kind"] = "task";
        h["packing"] = *packing;
        h["has_checkpoint"] = cp.has_value();
        outbox_.send(a.rank, kWork, h, cp.value_or(std::string()));
      } else if (all_given()) {
        if (next_round_loaded()) continue;  // serve the new round to this asker
        if (adaptive_ && !stopping_) return;  // the round's last results decide the next: wait
        outbox_.send(a.rank, kDone, json::object());
      } else {
        return;  // the remaining tasks wait for packings in preparation
      }
      asking_.pop_front();
    }
  }

  // The most expensive task not yet given whose packing is ready; tasks whose
  // packing failed are failed here with the reason.
  std::optional<std::size_t> next_task() {
    while (first_open_ < todo_.size() && given_[first_open_]) ++first_open_;
    for (std::size_t k = first_open_; k < todo_.size(); ++k) {
      if (given_[k]) continue;
      const TaskRecord& t = todo_[k];
      if (auto e = packing_error_.find(t.packing_hash); e != packing_error_.end()) {
        given_[k] = true;
        catalog_.start(t.id, o_.host);
        catalog_.fail(t.id, unpackable_failure(e->second), 0);
        ++report_.failed;
        continue;
      }
      if (packing_ready_.count(t.packing_hash)) return k;
    }
    return std::nullopt;
  }

  bool all_given() {
    while (first_open_ < todo_.size() && given_[first_open_]) ++first_open_;
    return first_open_ == todo_.size();
  }

  void on_result(const Message& m) {
    const json& h = m.header;
    --outstanding_;
    if (h["kind"] == "packing") {
      const std::string hash = h["hash"];
      if (h["ok"].get<bool>()) {
        catalog_.store_packing(hash, packing_params_.at(hash).dump(), h["scene"].get<std::string>(), h["meta"]);
        packing_ready_.insert(hash);
      } else if (h.value("interrupted", false)) {
        // stopped mid-preparation: nothing to record
      } else {
        packing_error_[hash] = h["error"].get<std::string>();
      }
      return;
    }
    const auto id = h["id"].get<std::int64_t>();
    const double seconds = h["seconds"].get<double>();
    if (h["interrupted"].get<bool>()) {
      ++report_.interrupted;
    } else if (h["ok"].get<bool>()) {
      catalog_.finish(id, h["outcome"], h["series"], seconds);
      ++report_.done;
    } else {
      catalog_.fail(id, h["error"].get<std::string>(), seconds);
      ++report_.failed;
    }
    if (o_.after_task) o_.after_task(report_.done + report_.failed);
  }

  const Session& session_;
  const CampaignSpec& spec_;
  Catalog& catalog_;
  const FarmOptions& o_;
  FarmReport report_;
  Outbox outbox_;
  std::vector<TaskRecord> todo_;
  std::vector<bool> given_;
  std::size_t first_open_ = 0;  // every task before it has been given
  std::map<std::string, json> packing_params_;
  std::deque<std::string> packings_to_give_;
  std::set<std::string> packing_ready_;
  std::map<std::string, std::string> packing_error_;
  std::deque<Asker> asking_;
  std::set<int> gone_;  // workers that said bye
  bool stopping_ = false;
  bool adaptive_ = false;   // more rounds may follow
  int outstanding_ = 0;     // packings and tasks given whose result is not in
};

// ---- workers ------------------------------------------------------------------

// Between a worker's compute threads and its main (communicating) thread.
class WorkerChannel {
 public:
  struct Outgoing {
    int tag;
    json header;
    std::string payload;
  };
  // A compute thread: ask rank 0 for work and wait for the answer.
  Message ask(const std::string& host) {
    std::promise<Message> answer;
    auto future = answer.get_future();
    {
      std::lock_guard lock(mutex_);
      outgoing_.push_back({kReady, {{"host", host}}, {}});
      waiting_.push_back(&answer);  // answers come back in the order asked
    }
    return future.get();
  }
  void post(int tag, json header, std::string payload = {}) {
    std::lock_guard lock(mutex_);
    outgoing_.push_back({tag, std::move(header), std::move(payload)});
  }
  // The main thread.
  std::deque<Outgoing> take_outgoing() {
    std::lock_guard lock(mutex_);
    return std::exchange(outgoing_, {});
  }
  void answer(Message m) {
    std::promise<Message>* p;
    {
      std::lock_guard lock(mutex_);
      if (waiting_.empty()) throw std::runtime_error("MPI: an answer from rank 0 that nobody asked for");
      p = waiting_.front();
      waiting_.pop_front();
    }
    p->set_value(std::move(m));
  }

 private:
  std::mutex mutex_;
  std::deque<Outgoing> outgoing_;
  std::deque<std::promise<Message>*> waiting_;
};

void compute_loop(WorkerChannel& channel, const CampaignSpec& spec, const std::atomic<bool>& stop) {
  const std::string host = host_name();
  for (;;) {
    const Message w = channel.ask(host);
    if (w.tag == kDone) return;
    const json& h = w.header;
    LapClock clock;
    if (h["kind"] == "packing") {
      json r{{"kind", "packing"}, {"hash", h["hash"]}};
      try {
        PackingResult p = prepare_packing(h["params"], spec.engine, &stop);
        r["ok"] = true;
        r["scene"] = std::move(p.scene_json);
        r["meta"] = std::move(p.meta);
      } catch (const StopRequested&) {
        r["ok"] = false;
        r["interrupted"] = true;  // prepared again on resume
      } catch (const std::exception& e) {
        r["ok"] = false;
        r["error"] = e.what();
      }
      channel.post(kResult, std::move(r));
      continue;
    }
    TaskInput input{task_from_header(h), h["packing"].get<std::string>(), std::nullopt};
    if (h["has_checkpoint"].get<bool>()) input.checkpoint = w.payload;
    json r{{"kind", "task"}, {"id", input.task.id}, {"interrupted", false}, {"ok", false}};
    try {
      TaskResult t = run_task(
          input,
          [&](const std::string& bytes, double time) {
            channel.post(kCheckpoint, {{"task", input.task.id}, {"time", time}, {"seconds", clock.lap()}}, bytes);
          },
          &stop);
      r["interrupted"] = t.interrupted;
      r["ok"] = !t.interrupted;
      r["outcome"] = std::move(t.outcome);
      r["series"] = std::move(t.series);
    } catch (const std::exception& e) {
      r["error"] = e.what();
    }
    r["seconds"] = clock.lap();
    channel.post(kResult, std::move(r));
  }
}

void work(const CampaignSpec& spec, const FarmOptions& o) {
  const int threads = o.threads > 0 ? o.threads : 1;
  WorkerChannel channel;
  std::atomic<bool> stop{false};
  std::atomic<int> running{threads};
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i)
    pool.emplace_back([&] {
      try {
        compute_loop(channel, spec, stop);
      } catch (const std::exception& e) {
        std::cerr << "jamfarm: MPI worker: " << e.what() << "\n";
        MPI_Abort(MPI_COMM_WORLD, 1);  // a broken worker: in-flight tasks stay running, retried on resume
      }
      --running;
    });
  Outbox outbox;
  bool told_stop = false;
  for (;;) {
    if (!told_stop && o.stop && o.stop->load()) {  // a signal reached this rank: everyone stops
      stop = true;
      told_stop = true;
      outbox.send(0, kStop, json::object());
    }
    const bool finished = running.load() == 0;  // read before the last posts are taken
    for (auto& m : channel.take_outgoing()) outbox.send(0, m.tag, m.header, m.payload);
    outbox.progress();
    if (finished) break;
    if (auto m = poll(0)) {
      if (m->tag == kStop) stop = true;
      else channel.answer(std::move(*m));
      continue;
    }
    sleep_briefly();
  }
  for (auto& t : pool) t.join();
  outbox.send(0, kBye, json::object());
  outbox.drain();
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() { MPI_Finalize(); }

std::string Session::broadcast(const std::string& text) const {
  long long n = static_cast<long long>(text.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD);
  return out;
}

void Session::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();
}

FarmReport run_campaign(const Session& session, const CampaignSpec& spec, const std::string& db_path,
                        const FarmOptions& options) {
  if (session.rank() != 0) {
    work(spec, options);
    return {};
  }
  // An error on rank 0 (a catalog of another campaign, a full disk) ends the
  // job: the workers wait for rank 0, and the catalog keeps what it committed.
  try {
    const WriterLock lock(db_path);
    Catalog catalog(db_path, Catalog::Access::read_write);
    return Coordinator(session, spec, catalog, options).run();
  } catch (const std::exception& e) {
    std::cerr << "jamfarm: error: " << e.what() << "\n";
    session.abort(1);
  }
}

}  // namespace jamfarm::mpi
