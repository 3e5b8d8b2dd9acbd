// The MPI side of `furrowsim sweep`: whether an MPI launcher started this process, and the
// few collective calls the sweep needs (ranks take cases; rank 0 writes the table). Only
// app/ links MPI; the sweep library itself is told its rank and the rank count.
#pragma once

namespace furrow::app {

/// True when an MPI launcher (mpirun / mpiexec / srun with PMI) started this process,
/// judged by the variables launchers set (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK); a plain
/// start never initialises MPI.
bool launched_by_mpi();

/// MPI_COMM_WORLD for the lifetime of the object: MPI_Init on construction, MPI_Finalize on
/// destruction. At most one per process.
class MpiWorld {
 public:
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  void barrier() const;
  /// The maximum / the sum of `x` over all ranks (collective: every rank must call it).
  [[nodiscard]] int max(int x) const;
  [[nodiscard]] int sum(int x) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace furrow::app
