#include "host/train/mpi_session.h"

#include <cstdlib>

#ifdef EP_HAVE_MPI
#include <mpi.h>
#endif

namespace ep::train {
namespace {
MpiSession* session = nullptr;
}

bool launched_by_mpi_launcher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

bool mpi_available() {
#ifdef EP_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef EP_HAVE_MPI
  if (launched_by_mpi_launcher()) {
    int provided = 0;
    // Only the main thread calls MPI; worker threads run episodes.
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    active_ = true;
  }
#endif
  session = this;
}

MpiSession::~MpiSession() {
#ifdef EP_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
  session = nullptr;
}

MpiSession* current_mpi_session() { return session; }

}  // namespace ep::train
