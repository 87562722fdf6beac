#include "host/train/mpi_evaluator.h"

#include <mpi.h>
#include <type_traits>

namespace ep::train {

// Results travel as raw bytes: every rank runs the same binary, so the layout is the same.
static_assert(std::is_trivially_copyable_v<EpisodeResult>);

MpiEvaluator::MpiEvaluator(PopulationEvaluator& local, int rank, int size)
    : local_(local), rank_(rank), size_(size) {}

std::vector<EpisodeResult> MpiEvaluator::evaluate(std::span<const Design> designs,
                                                  std::span<const std::uint64_t> seeds) {
  const std::size_t jobs = designs.size() * seeds.size();
  std::vector<std::size_t> mine;
  for (std::size_t job = std::size_t(rank_); job < jobs; job += std::size_t(size_))
    mine.push_back(job);
  const std::vector<EpisodeResult> local = local_.evaluate_jobs(designs, seeds, mine);

  // Rank r holds jobs r, r + size, ...: its count and its place in the gathered buffer.
  std::vector<int> byte_counts(static_cast<std::size_t>(size_));
  std::vector<int> byte_offsets(static_cast<std::size_t>(size_));
  int offset = 0;
  for (int rank = 0; rank < size_; ++rank) {
    const std::size_t count =
        jobs > std::size_t(rank)
            ? (jobs - std::size_t(rank) + std::size_t(size_) - 1) / std::size_t(size_)
            : 0;
    byte_counts[std::size_t(rank)] = int(count * sizeof(EpisodeResult));
    byte_offsets[std::size_t(rank)] = offset;
    offset += byte_counts[std::size_t(rank)];
  }
  std::vector<EpisodeResult> gathered(jobs);
  MPI_Allgatherv(local.data(), int(local.size() * sizeof(EpisodeResult)), MPI_BYTE, gathered.data(),
                 byte_counts.data(), byte_offsets.data(), MPI_BYTE, MPI_COMM_WORLD);
  std::vector<EpisodeResult> results(jobs);
  std::size_t slot = 0;
  for (int rank = 0; rank < size_; ++rank) {
    for (std::size_t job = std::size_t(rank); job < jobs; job += std::size_t(size_)) {
      results[job] = gathered[slot++];
    }
  }
  return results;
}

bool MpiEvaluator::agree_to_stop(bool requested_here) {
  int local = requested_here ? 1 : 0;
  int any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return any != 0;
}

}  // namespace ep::train
