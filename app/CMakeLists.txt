add_executable(furrowsim furrowsim_main.cpp sweep_command.cpp doe_command.cpp calibrate_command.cpp
                         diagnose_command.cpp mpi_ranks.cpp)
add_dependencies(furrowsim furrow_version)
# MPI (OpenMPI from Debian) for `furrowsim sweep` under mpirun: the app only, never the libraries.
find_package(MPI REQUIRED COMPONENTS C)
target_link_libraries(furrowsim PRIVATE furrow_scenarios furrow_diagnosis furrow_doe nlohmann_json::nlohmann_json CLI11::CLI11 MPI::MPI_C furrow_warnings)
