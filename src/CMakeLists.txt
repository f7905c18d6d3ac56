# The texture unit's stages (bit-exact and golden) and their shared core: fixed point,
# configuration, scenes, traces. One folder per stage (SPEC §2).
file(GLOB_RECURSE TEXSIM_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(texsim_model STATIC ${TEXSIM_MODEL_SOURCES})
target_include_directories(texsim_model PUBLIC ${PROJECT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(texsim_model PUBLIC TEXSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(texsim_model PUBLIC nlohmann_json::nlohmann_json glm::glm texsim_highway
                                   OpenImageIO::OpenImageIO)
