# Testbench, timing model and command line (SPEC §5, §6).
file(GLOB_RECURSE TEXSIM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TEXSIM_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(texsim_sim STATIC ${TEXSIM_SIM_SOURCES})
target_include_directories(texsim_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                      # the stages' lane code (src/*/…-inl.h) that the fast
                                      # path composes over batches
                                      PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(texsim_sim PUBLIC texsim_model CLI11::CLI11 OpenImageIO::OpenImageIO
                                 embree)

add_executable(texsim cli/main.cpp)
target_link_libraries(texsim PRIVATE texsim_sim)
