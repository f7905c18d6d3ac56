# `cmake --install BUILD [--prefix DIR]` (docs/building.md "Installing texsim and using it from
# another project"): the texsim binary, the libraries (static), the public headers, the CMake
# package (find_package(texsim CONFIG), targets texsim::texsim for the model and texsim::NAME for
# the layers above it) and a pkg-config file for the model (texsim.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TEXSIM_INSTALLED_LIBRARIES texsim_model texsim_highway texsim_geometry texsim_unit
                               texsim_testbench texsim_plot texsim_timing texsim_verify
                               texsim_tools texsim_c)
set_target_properties(texsim_model PROPERTIES EXPORT_NAME texsim)
set_target_properties(texsim_highway PROPERTIES EXPORT_NAME highway)
foreach(layer geometry unit testbench plot timing verify tools c)
  set_target_properties(texsim_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()

install(TARGETS texsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The sanitizer build's texsim links the image I/O module (src/CMakeLists.txt): found beside it.
set_target_properties(texsim PROPERTIES INSTALL_RPATH "\$ORIGIN/../${CMAKE_INSTALL_LIBDIR}/texsim")
# The image I/O module (src/image_io/image_io.hpp), found by texsim at ../lib/texsim.
# (In the sanitizer build it is a shared library the model links: exported with it.)
install(TARGETS texsim_oiio EXPORT texsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/texsim)
install(TARGETS ${TEXSIM_INSTALLED_LIBRARIES} EXPORT texsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# <texsim/*.hpp> (and the C API's <texsim/texsim.h>), and the layers' headers under texsim/sim
# ("unit/pipeline.hpp", …).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/texsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/texsim/sim
        FILES_MATCHING PATTERN "*.hpp")

set(TEXSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/texsim)
install(EXPORT texsimTargets NAMESPACE texsim:: DESTINATION ${TEXSIM_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/texsimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/texsimConfig.cmake
                              INSTALL_DESTINATION ${TEXSIM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/texsimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/texsimConfig.cmake ${PROJECT_BINARY_DIR}/texsimConfigVersion.cmake
        DESTINATION ${TEXSIM_CMAKE_DIR})

# pkg-config: the prefix is the one given at install time (cmake --install --prefix DIR), so
# the file is written then rather than at configure time.
install(CODE "
  set(CMAKE_INSTALL_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  configure_file(\"${CMAKE_CURRENT_LIST_DIR}/texsim.pc.in\" \"${PROJECT_BINARY_DIR}/texsim.pc\" @ONLY)
  file(INSTALL \"${PROJECT_BINARY_DIR}/texsim.pc\"
       DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
")
