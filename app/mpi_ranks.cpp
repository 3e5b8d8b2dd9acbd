#include "app/mpi_ranks.h"

// C API only: keep OpenMPI's deprecated C++ bindings (and their warnings) out.
#define OMPI_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>
#include <initializer_list>

namespace furrow::app {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

MpiWorld::MpiWorld() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

void MpiWorld::barrier() const { MPI_Barrier(MPI_COMM_WORLD); }

int MpiWorld::max(int x) const {
  int r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

int MpiWorld::sum(int x) const {
  int r = 0;
  MPI_Allreduce(&x, &r, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  return r;
}

}  // namespace furrow::app
