# libpd: points and bonds, HDF5 schema, neighbours, materials, damage, contact, integrator.
file(GLOB _pd_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pdcore STATIC ${_pd_src})
target_include_directories(pdcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pdcore
  PUBLIC pdgeom OpenMP::OpenMP_CXX
  PRIVATE HDF5::HDF5 Eigen3::Eigen)
target_compile_definitions(pdcore PRIVATE PDCGM_VERSION="${PROJECT_VERSION}")
# MPI is optional (docs/mpi.md): pdsolve then runs distributed under mpirun.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(pdcore PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pdcore PRIVATE PDCGM_HAVE_MPI=1)
endif()
