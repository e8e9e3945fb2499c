#include "app/cli/mpi_evaluator.h"

#include "app/cli/cli_util.h"
#include "core/optim/thread_pool_evaluator.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <thread>

namespace roombots::cli {

using namespace roombots::optim;

namespace {

// the kinds of message (MPI tags)
constexpr int kJobTag = 1;
constexpr int kResultTag = 2;
constexpr int kStopTag = 3;
constexpr int kDoneTag = 4;

using Clock = std::chrono::steady_clock;
constexpr Clock::time_point kForever = Clock::time_point::max();

// appends the bytes of a plain value
template <typename T>
void put(std::vector<char>& bytes, const T& value) {
    const char* p = reinterpret_cast<const char*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
}

// reads a plain value at *at; false when the message is too short
template <typename T>
bool take(const std::vector<char>& bytes, size_t* at, T* value) {
    if (bytes.size() < *at + sizeof(T))
        return false;
    std::memcpy(value, bytes.data() + *at, sizeof(T));
    *at += sizeof(T);
    return true;
}

// whether a message from source with tag is there (MPI_ANY_SOURCE, MPI_ANY_TAG allowed)
bool probe(int source, int tag, MPI_Status* status) {
    int flag = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, status);
    return flag != 0;
}

// waits for a message until deadline. A blocking MPI_Recv spins on its core; this polls,
// yielding for the first 200 us (an answer that comes quickly is taken at once), then sleeps
// between polls (50 us, growing to 1 ms), so that a waiting rank leaves its core to the ranks
// that compute. False on timeout.
bool waitForMessage(int source, int tag, Clock::time_point deadline, MPI_Status* status) {
    const Clock::time_point spinUntil = Clock::now() + std::chrono::microseconds(200);
    std::chrono::microseconds pause(50);
    for (;;) {
        if (probe(source, tag, status))
            return true;
        const Clock::time_point now = Clock::now();
        if (now >= deadline)
            return false;
        if (now < spinUntil) {
            std::this_thread::yield();
            continue;
        }
        const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
        std::this_thread::sleep_for(std::min(pause, left));
        pause = std::min(pause * 2, std::chrono::microseconds(1000));
    }
}

// receives the message status announced
std::vector<char> receive(const MPI_Status& status) {
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    std::vector<char> bytes(static_cast<size_t>(std::max(0, count)));
    MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    return bytes;
}

std::vector<char> encodeJob(const Candidate& c) {
    std::vector<char> bytes;
    bytes.reserve(12 + 8 * static_cast<size_t>(c.x.size()));
    put(bytes, c.id);
    put(bytes, static_cast<quint32>(c.x.size()));
    for (Eigen::Index i = 0; i < c.x.size(); ++i)
        put(bytes, c.x[i]);
    return bytes;
}

bool decodeJob(const std::vector<char>& bytes, Candidate* c) {
    size_t at = 0;
    quint32 n = 0;
    if (!take(bytes, &at, &c->id) || !take(bytes, &at, &n) || bytes.size() != at + 8 * size_t(n))
        return false;
    c->x.resize(n);
    for (quint32 i = 0; i < n; ++i)
        take(bytes, &at, &c->x[i]);
    return true;
}

std::vector<char> encodeResult(const EvaluationResult& r) {
    std::vector<char> bytes;
    put(bytes, r.id);
    put(bytes, static_cast<quint8>(r.evaluation.ok ? 1 : 0));
    put(bytes, r.evaluation.value);
    const QByteArray error = r.evaluation.error.toUtf8();
    bytes.insert(bytes.end(), error.constBegin(), error.constEnd());
    return bytes;
}

bool decodeResult(const std::vector<char>& bytes, EvaluationResult* r) {
    size_t at = 0;
    quint8 ok = 0;
    if (!take(bytes, &at, &r->id) || !take(bytes, &at, &ok) ||
        !take(bytes, &at, &r->evaluation.value))
        return false;
    r->evaluation.ok = ok != 0;
    r->evaluation.error = QString::fromUtf8(bytes.data() + at, static_cast<int>(bytes.size() - at));
    return true;
}

// what each rank tells rank 0 before the first job
struct ReadyRecord {
    qint32 code = 0;
    qint32 threads = 1;
    char hash[32] = {};
};

}  // namespace

// --------------------------------------------------------------------------------------------
// the session

MpiSession::MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    threads_.assign(static_cast<size_t>(size_), 1);
}

MpiSession::~MpiSession() {
    // workers waiting for jobs that never come would keep MPI_Finalize from returning
    stopWorkers();
    MPI_Finalize();
}

int MpiSession::agree(const QString& command, int code, const QByteArray& problemHash, int threads,
                      int* rankZeroCode) {
    // every rank's state to rank 0
    ReadyRecord mine;
    mine.code = code;
    mine.threads = threads;
    std::memcpy(mine.hash, problemHash.constData(),
                std::min<size_t>(sizeof(mine.hash), static_cast<size_t>(problemHash.size())));
    std::vector<ReadyRecord> all(rank_ == 0 ? static_cast<size_t>(size_) : 0);
    MPI_Gather(&mine, sizeof(ReadyRecord), MPI_BYTE, all.data(), sizeof(ReadyRecord), MPI_BYTE, 0,
               MPI_COMM_WORLD);
    // rank 0 decides for everybody
    int decision = code;
    if (rank_ == 0) {
        const auto hex = [](const char* hash) {
            return QByteArray(hash, 6).toHex();  // enough to tell two files apart
        };
        for (int k = 1; k < size_; ++k) {
            const ReadyRecord& r = all[static_cast<size_t>(k)];
            threads_[static_cast<size_t>(k)] = std::max(1, static_cast<int>(r.threads));
            if (r.code != 0) {
                if (code == 0)
                    err() << command << ": rank " << k << " could not start (exit code " << r.code
                          << "; see its messages)\n";
                decision = std::max(decision, static_cast<int>(r.code));
            } else if (code == 0 && std::memcmp(r.hash, mine.hash, sizeof(mine.hash)) != 0) {
                err() << command << ": rank " << k
                      << " read a different problem than rank 0 (SHA-256 " << hex(r.hash)
                      << "... against " << hex(mine.hash)
                      << "...): every rank must read the same FILE\n";
                decision = std::max(decision, 1);
            }
        }
        threads_[0] = threads;
        err().flush();
    }
    int verdict[2] = {decision, code};  // and rank 0's own code
    MPI_Bcast(verdict, 2, MPI_INT, 0, MPI_COMM_WORLD);
    decision = verdict[0];
    if (rankZeroCode)
        *rankZeroCode = verdict[1];
    agreed_ = decision == 0;
    return decision;
}

void MpiSession::stopWorkers(const std::vector<quint64>& jobsSent) {
    if (rank_ != 0 || !agreed_ || stopped_)
        return;
    stopped_ = true;
    // stop, with the number of jobs each one has to take before it may finish
    const int workers = size_ - 1;
    std::vector<std::vector<char>> messages(static_cast<size_t>(workers));
    std::vector<MPI_Request> requests(static_cast<size_t>(workers), MPI_REQUEST_NULL);
    for (int w = 1; w <= workers; ++w) {
        std::vector<char>& m = messages[static_cast<size_t>(w - 1)];
        put(m, jobsSent.empty() ? quint64(0) : jobsSent.at(static_cast<size_t>(w - 1)));
        MPI_Isend(m.data(), static_cast<int>(m.size()), MPI_BYTE, w, kStopTag, MPI_COMM_WORLD,
                  &requests[static_cast<size_t>(w - 1)]);
    }
    // until each one is done, dropping the results still on their way
    for (int done = 0; done < workers;) {
        MPI_Status status;
        waitForMessage(MPI_ANY_SOURCE, MPI_ANY_TAG, kForever, &status);
        receive(status);
        if (status.MPI_TAG == kDoneTag)
            ++done;
    }
    MPI_Waitall(workers, requests.data(), MPI_STATUSES_IGNORE);
}

void MpiSession::abort(const QString& message, int code) {
    err() << message << "\n";
    err().flush();
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return
}

// --------------------------------------------------------------------------------------------
// rank 0: the evaluator

MpiEvaluator::MpiEvaluator(MpiSession& session) : session_(session) {
    for (int w = 1; w < session.size(); ++w) {
        Worker worker;
        worker.rank = w;
        worker.capacity = 2 * session.threads().at(static_cast<size_t>(w));
        workers_.push_back(worker);
    }
}

MpiEvaluator::~MpiEvaluator() {
    std::vector<quint64> sent;
    for (const Worker& w : workers_)
        sent.push_back(w.sent);
    session_.stopWorkers(sent);
    // every worker took its jobs before it said done
    for (Send& s : sends_)
        MPI_Wait(&s.request, MPI_STATUS_IGNORE);
}

void MpiEvaluator::submit(const std::vector<Candidate>& candidates) {
    waiting_.insert(waiting_.end(), candidates.begin(), candidates.end());
    dispatch();
}

// hands the waiting candidates out in order, each to the worker with the most free places
void MpiEvaluator::dispatch() {
    while (!waiting_.empty()) {
        Worker* best = nullptr;
        int bestFree = 0;
        for (Worker& w : workers_) {
            const int free = w.capacity - static_cast<int>(w.running.size());
            if (free > bestFree) {
                best = &w;
                bestFree = free;
            }
        }
        if (!best)
            return;
        const Candidate& c = waiting_.front();
        Send& s = sends_.emplace_back();
        s.bytes = encodeJob(c);
        MPI_Isend(s.bytes.data(), static_cast<int>(s.bytes.size()), MPI_BYTE, best->rank, kJobTag,
                  MPI_COMM_WORLD, &s.request);
        best->running.insert(c.id);
        ++best->sent;
        waiting_.pop_front();
    }
}

// forgets the sends that are complete
void MpiEvaluator::reapSends() {
    for (auto it = sends_.begin(); it != sends_.end();) {
        int flag = 0;
        MPI_Test(&it->request, &flag, MPI_STATUS_IGNORE);
        it = flag ? sends_.erase(it) : std::next(it);
    }
}

// takes the results that are there; each freed place gets the next waiting candidate
void MpiEvaluator::receiveResults(std::vector<EvaluationResult>* out) {
    MPI_Status status;
    while (probe(MPI_ANY_SOURCE, kResultTag, &status)) {
        const std::vector<char> bytes = receive(status);
        EvaluationResult r;
        const int w = status.MPI_SOURCE - 1;
        if (!decodeResult(bytes, &r) || w < 0 || w >= workerCount() ||
            workers_[static_cast<size_t>(w)].running.erase(r.id) == 0)
            session_.abort(QStringLiteral("roombots optimize: --mpi: rank %1 sent a result "
                                          "rank 0 did not ask for (do all ranks run the same "
                                          "roombots?)")
                               .arg(status.MPI_SOURCE),
                           1);
        out->push_back(std::move(r));
        dispatch();
    }
}

std::vector<EvaluationResult> MpiEvaluator::collect(int timeoutMs) {
    std::vector<EvaluationResult> out;
    reapSends();
    receiveResults(&out);
    if (out.empty() && timeoutMs > 0 && outstanding() > 0) {
        const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(timeoutMs);
        MPI_Status status;
        while (out.empty() && waitForMessage(MPI_ANY_SOURCE, kResultTag, deadline, &status))
            receiveResults(&out);
    }
    return out;
}

int MpiEvaluator::outstanding() const {
    size_t n = waiting_.size();
    for (const Worker& w : workers_)
        n += w.running.size();
    return static_cast<int>(n);
}

int MpiEvaluator::cancel() {
    const int dropped = static_cast<int>(waiting_.size());
    waiting_.clear();
    return dropped;
}

// --------------------------------------------------------------------------------------------
// ranks 1..N-1: the workers

int serveMpiJobs(MpiSession& session, OFCalculator& calculator, int threads) {
    threads = std::max(1, threads);
    std::unique_ptr<Evaluator> evaluator;
    if (threads == 1)
        evaluator = std::make_unique<SerialEvaluator>(calculator);
    else
        evaluator = std::make_unique<ThreadPoolEvaluator>(calculator, threads);
    std::deque<Candidate> waiting;  // received, not started
    quint64 received = 0;
    const auto bad = [&session](const char* what) {
        session.abort(QStringLiteral("roombots optimize: --mpi: rank %1 got a malformed %2 "
                                     "message from rank 0 (do all ranks run the same roombots?)")
                          .arg(session.rank())
                          .arg(QLatin1String(what)),
                      1);
    };
    for (;;) {
        // everything rank 0 sent so far, in order; wait when there is nothing to do
        const bool busy = !waiting.empty() || evaluator->outstanding() > 0;
        MPI_Status status;
        if (busy ? probe(0, MPI_ANY_TAG, &status)
                 : waitForMessage(0, MPI_ANY_TAG, kForever, &status)) {
            const std::vector<char> bytes = receive(status);
            if (status.MPI_TAG == kStopTag) {
                // the jobs still running finish unreported; those on their way are dropped
                quint64 total = 0;
                size_t at = 0;
                if (!take(bytes, &at, &total) || total < received)
                    bad("stop");
                evaluator->cancel();
                while (evaluator->outstanding() > 0)
                    evaluator->collect(50);
                for (; received < total; ++received) {
                    waitForMessage(0, kJobTag, kForever, &status);
                    receive(status);
                }
                MPI_Send(nullptr, 0, MPI_BYTE, 0, kDoneTag, MPI_COMM_WORLD);
                return 0;
            }
            Candidate c;
            if (status.MPI_TAG != kJobTag || !decodeJob(bytes, &c))
                bad("job");
            ++received;
            waiting.push_back(std::move(c));
            continue;
        }
        // one job per thread; the results straight back
        while (!waiting.empty() && evaluator->outstanding() < threads) {
            evaluator->submit({waiting.front()});
            waiting.pop_front();
        }
        for (const EvaluationResult& r : evaluator->collect(threads == 1 ? 0 : 2)) {
            const std::vector<char> bytes = encodeResult(r);
            MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kResultTag,
                     MPI_COMM_WORLD);
        }
    }
}

}  // namespace roombots::cli
