// Candidate evaluation spread over MPI ranks, each with its own threads: job j of a generation
// (candidate-major, as CandidateEvaluator numbers them) runs on rank j % size, and every rank
// receives every result (MPI_Allgatherv). Each rank runs the same deterministic CMA-ES on the
// same results, so all stay in step and the run equals the single-process run bit for bit.
// Built only with MPI (EP_HAVE_MPI).
#pragma once

#include "host/train/population_evaluator.h"

namespace ep::train {

class MpiEvaluator final : public CandidateEvaluator {
 public:
  // `local` evaluates this rank's share with its threads.
  MpiEvaluator(PopulationEvaluator& local, int rank, int size);

  std::vector<EpisodeResult> evaluate(std::span<const Design> designs,
                                      std::span<const std::uint64_t> seeds) override;
  bool agree_to_stop(bool requested_here) override;

 private:
  PopulationEvaluator& local_;
  int rank_;
  int size_;
};

}  // namespace ep::train
