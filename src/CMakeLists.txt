# The texture unit's stages (bit-exact and golden) and their shared core: fixed point,
# configuration, scenes, traces. One folder per stage (SPEC §2).
# A pixel's path in folder order; a new source file is added here by name.
set(TEXSIM_MODEL_SOURCES
    # the shared core: configuration, scenes (strict JSON), traces
    core/config.cpp
    core/strict_json.cpp
    core/scene.cpp
    core/scene_volume.cpp
    core/trace.cpp
    core/trace_diff.cpp
    core/zstd_stream.cpp
    # image files, through the OpenImageIO module loaded on first use
    image_io/image_io.cpp
    # the SIMD target (the lane code's dispatch)
    lanes/simd.cpp
    # the stages, each with its golden
    perspective/perspective_setup.cpp
    perspective/perspective_unit.cpp
    lod/lod_setup.cpp
    lod/lod_unit.cpp
    lod/surface_lod.cpp
    chain/chain.cpp
    blockcodec/block_decode.cpp
    blockcodec/block_decode_golden.cpp
    blockcodec/dds.cpp
    address/texture.cpp
    address/glyphs.cpp
    address/address.cpp
    address/address_unit.cpp
    fetch/fetch.cpp
    trilinear/trilinear.cpp
    contour/contour.cpp
    contour/contour_golden.cpp
    # free forms and volumes
    volume/cordic_sqrt.cpp
    volume/mapping.cpp
    volume/volume_texture.cpp
    volume/volume_file.cpp
    volume/phantom.cpp
    volume/ray_march.cpp)
list(TRANSFORM TEXSIM_MODEL_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(texsim_model STATIC ${TEXSIM_MODEL_SOURCES})
target_include_directories(texsim_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(texsim_model PUBLIC TEXSIM_VERSION="${PROJECT_VERSION}")
# zstd (de)compresses .zst traces; no public header names it. OpenImageIO is not linked: image
# files are read and written by the module below, loaded on first use (image_io/image_io.hpp).
target_link_libraries(texsim_model PUBLIC nlohmann_json::nlohmann_json glm::glm texsim_highway
                                   PRIVATE zstd::libzstd_shared ${CMAKE_DL_LIBS})

# The image I/O module, libtexsim_oiio.so: the only code that links OpenImageIO (the tests
# aside). Built into BUILD/lib/texsim and installed into LIBDIR/texsim, so that an executable in
# BUILD/sim, BUILD/tests or PREFIX/bin finds it at ../lib/texsim.
if(TEXSIM_SANITIZE)
  # The sanitizer build links the module at start instead: LeakSanitizer's thread tracer (GCC
  # 12's) crashes at exit scanning the threads of an OpenImageIO loaded by dlopen. dlopen then
  # returns the module already loaded; everything else is the same.
  add_library(texsim_oiio SHARED image_io/oiio_module.cpp)
  target_link_libraries(texsim_model INTERFACE "-Wl,--no-as-needed" texsim_oiio "-Wl,--as-needed")
  target_compile_definitions(texsim_model PUBLIC TEXSIM_IMAGE_IO_PRELINKED=1)
else()
  add_library(texsim_oiio MODULE image_io/oiio_module.cpp)
endif()
target_include_directories(texsim_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(texsim_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(texsim_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/texsim)
set_source_files_properties(image_io/image_io.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEXSIM_IMAGE_IO_INSTALLED=\"${CMAKE_INSTALL_FULL_LIBDIR}/texsim/libtexsim_oiio.so\";TEXSIM_IMAGE_IO_BUILT=\"${PROJECT_BINARY_DIR}/lib/texsim/libtexsim_oiio.so\"")
# Whatever reads an image needs the module built.
if(NOT TEXSIM_SANITIZE)
  add_dependencies(texsim_model texsim_oiio)
endif()
