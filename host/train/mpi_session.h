// MPI for `mpirun -n N ep train ...`: the process-wide MPI lifetime, and whether this process
// was started by an MPI launcher at all (so a plain `ep` never initializes MPI).
//
// Compiled with MPI (EP_HAVE_MPI, Debian's libopenmpi-dev) the session initializes MPI when
// launched by mpirun; without it, launched_by_mpi_launcher() still answers, so that `ep train`
// can say that this build cannot take part instead of training N separate copies.
#pragma once

namespace ep::train {

// True when environment variables of an MPI launcher (Open MPI, MPICH/PMI) are present.
bool launched_by_mpi_launcher();

// Whether this build has MPI support.
bool mpi_available();

class MpiSession {
 public:
  // Initializes MPI if available and launched by mpirun; otherwise a single-process session.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

// The session `ep` main created, or nullptr before/after.
MpiSession* current_mpi_session();

}  // namespace ep::train
