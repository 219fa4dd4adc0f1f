# libpd: points and bonds, HDF5 schema, neighbours, materials, damage, contact, integrator.
# Sources are in one folder per subsystem (README.md); a private header is included by its
# bare name from any folder, so each folder is a private include directory.
set(_pd_folders common core contact parallel pack sample io run)
set(_pd_src)
set(_pd_private_include)
foreach(_folder ${_pd_folders})
  file(GLOB _folder_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${_folder}/*.cpp)
  list(APPEND _pd_src ${_folder_src})
  list(APPEND _pd_private_include ${CMAKE_CURRENT_SOURCE_DIR}/src/${_folder})
endforeach()
# A source left directly in src/ (say, from a branch older than the folders) would not be
# built: stop with where it belongs instead of failing at link time.
file(GLOB _pd_unfiled ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
if(_pd_unfiled)
  message(FATAL_ERROR "libpd: move ${_pd_unfiled} into its subsystem folder (libpd/README.md)")
endif()
add_library(pdcore STATIC ${_pd_src})
target_include_directories(pdcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${_pd_private_include})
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

# pdreport: the campaign report (postproc) from result files alone. It uses io/ (the result
# file, XDMF, atomic writes) and the model types, never the solver, contact or packing.
file(GLOB _report_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/*.cpp)
add_library(pdreport STATIC ${_report_src})
target_include_directories(pdreport PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/common ${CMAKE_CURRENT_SOURCE_DIR}/src/report)
target_link_libraries(pdreport PUBLIC pdcore)
