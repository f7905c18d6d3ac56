# Debian 12's OpenImageIO target lists /usr/include/opencv4, which does not exist without
# libopencv-dev and makes CMake's generate step fail: drop it (SPEC §2). Included after
# find_package(OpenImageIO) by cmake/Dependencies.cmake.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()
