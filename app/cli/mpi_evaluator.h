#pragma once
// `roombots optimize --mpi`: the evaluations of an optimization on the ranks of an MPI job,
// started by the cluster's own launcher (mpirun -n N roombots optimize FILE --mpi ...).
// Rank 0 runs the optimizer through the usual driver (run.h) with an MpiEvaluator; ranks
// 1..N-1 run serveMpiJobs(). Every rank reads the same FILE and builds the same objective;
// MpiSession::agree() checks that before the first job. MPI stays in app/cli: core knows only
// the Evaluator interface.
//
// Messages on MPI_COMM_WORLD, as bytes in the host's layout (every rank runs the same binary):
//   job     0 -> w   id (u64), n (u32), x (n doubles)
//   result  w -> 0   id (u64), ok (u8), value (double), error (UTF-8, the rest of the message)
//   stop    0 -> w   jobs rank 0 sent to w in total (u64): w takes them, drops them, says done
//   done    w -> 0   (empty): w stopped and holds no message of rank 0 any more
// A rank that dies ends the whole job (Open MPI's default); the checkpoint of rank 0 is what
// survives it (--checkpoint, then --resume).

#include "core/optim/evaluator.h"

#include <mpi.h>
#include <QByteArray>
#include <QString>
#include <list>
#include <set>
#include <vector>

namespace roombots::cli {

/// MPI in this process: MPI_Init_thread (funneled: only the calling thread uses MPI) in the
/// constructor, MPI_Finalize in the destructor. One per process.
class MpiSession {
public:
    MpiSession();
    /// Rank 0 first stops the workers when no MpiEvaluator did; then MPI_Finalize.
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    /// This process's rank in MPI_COMM_WORLD, 0 for the optimizer.
    int rank() const { return rank_; }
    /// Number of ranks of the job.
    int size() const { return size_; }

    /// Collective (every rank calls it once, before any job): whether all ranks can start.
    /// code is this rank's exit code so far (0: ready), problemHash identifies the objective
    /// it built (a hash of FILE's bytes), threads its evaluation threads. Rank 0 prints which
    /// ranks failed or read a different FILE. Returns 0 when every rank is ready with the same
    /// problem, otherwise the exit code every rank should return; rankZeroCode (optional)
    /// receives the code of rank 0.
    int agree(const QString& command, int code, const QByteArray& problemHash, int threads,
              int* rankZeroCode = nullptr);

    /// Evaluation threads of each rank (index: rank), known after agree().
    const std::vector<int>& threads() const { return threads_; }

    /// Rank 0: tells every worker the run is over (jobsSent[w - 1]: the jobs sent to rank w,
    /// empty: none) and waits until each has stopped, dropping results still coming in. Only
    /// the first call does anything.
    void stopWorkers(const std::vector<quint64>& jobsSent = {});

    /// Prints message on stderr and ends every rank of the job with code (MPI_Abort).
    [[noreturn]] void abort(const QString& message, int code);

private:
    int rank_ = 0;
    int size_ = 1;
    bool agreed_ = false;
    bool stopped_ = false;
    std::vector<int> threads_;
};

/// Evaluation on the other ranks of an MPI job, for rank 0. Candidates go out in submission
/// order to the worker with the fewest running, at most two per evaluation thread of each (so
/// a worker has its next job when it finishes one); results come back by candidate id.
class MpiEvaluator : public optim::Evaluator {
public:
    /// session: rank 0 of a job of at least two ranks, after MpiSession::agree(); it must
    /// outlive this evaluator.
    explicit MpiEvaluator(MpiSession& session);
    /// Stops the workers (MpiSession::stopWorkers) and completes the sends.
    ~MpiEvaluator() override;

    void submit(const std::vector<optim::Candidate>& candidates) override;
    std::vector<optim::EvaluationResult> collect(int timeoutMs) override;
    int outstanding() const override;
    /// Drops the candidates not handed to a worker yet; jobs on workers still come back.
    int cancel() override;

    /// Number of evaluating ranks (size - 1).
    int workerCount() const { return static_cast<int>(workers_.size()); }

private:
    /// A rank evaluating jobs, as rank 0 sees it.
    struct Worker {
        int rank = 0;
        int capacity = 2;           // jobs it may hold at once
        std::set<quint64> running;  // ids sent, result not received yet
        quint64 sent = 0;           // jobs sent in total
    };
    /// A send in progress and the bytes it reads.
    struct Send {
        MPI_Request request = MPI_REQUEST_NULL;
        std::vector<char> bytes;
    };

    void dispatch();
    void reapSends();
    void receiveResults(std::vector<optim::EvaluationResult>* out);

    MpiSession& session_;
    std::vector<Worker> workers_;
    std::list<optim::Candidate> waiting_;  // not handed out yet, in submission order
    std::list<Send> sends_;
};

/// Ranks 1..N-1 of an MPI job (after MpiSession::agree()): evaluates the jobs of rank 0 with
/// calculator on threads threads until rank 0 says stop. Returns the exit code (0).
int serveMpiJobs(MpiSession& session, optim::OFCalculator& calculator, int threads);

}  // namespace roombots::cli
