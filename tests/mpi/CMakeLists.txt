# The domain decomposition against one process, under mpirun with 1–4 ranks (oversubscribed on a
# 2-core machine; one OpenMP thread per rank so that the ranks do not fight over the cores).
add_executable(undex_mpi_tests test_distributed.cpp)
target_link_libraries(undex_mpi_tests PRIVATE undex_solver GTest::gtest MPI::MPI_C)
foreach(ranks 1 2 3 4)
  add_test(NAME Mpi.ranks_${ranks}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
            ${MPIEXEC_PREFLAGS} $<TARGET_FILE:undex_mpi_tests> ${MPIEXEC_POSTFLAGS})
  # Root in containers and CI: OpenMPI refuses it unless told both variables.
  set_tests_properties(Mpi.ranks_${ranks} PROPERTIES LABELS mpi PROCESSORS ${ranks}
    ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
