# libFuzzer harnesses (issue 12, item 7). Configure with the `fuzz` preset (Debian clang, ASan +
# UBSan, build/fuzz): the engine is compiled with -fsanitize=fuzzer-no-link so the fuzzer sees its
# coverage. See docs/reliability.md, "Fuzzing".
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GUIDEWAY_BUILD_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()
# The harnesses reach the job reader and the journal only. The engine library they link is the
# core's sources without the cube writer: storage/cube.cpp captures a structured binding in a
# lambda, which clang accepts only from version 16 (Debian 12 has 14).
set(GUIDEWAY_FUZZ_SOURCES ${GUIDEWAY_CORE_SOURCES})
list(FILTER GUIDEWAY_FUZZ_SOURCES EXCLUDE REGEX "/storage/cube\\.cpp$")
add_library(guideway_fuzz_core STATIC ${GUIDEWAY_FUZZ_SOURCES} ${GUIDEWAY_VERSION_SOURCE})
add_dependencies(guideway_fuzz_core guideway_version)
target_include_directories(guideway_fuzz_core PUBLIC ${CMAKE_SOURCE_DIR}/engine/include)
target_include_directories(guideway_fuzz_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(guideway_fuzz_core
  PUBLIC guideway_physics Eigen3::Eigen yaml-cpp TBB::tbb ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
target_compile_definitions(guideway_fuzz_core PUBLIC ${HDF5_DEFINITIONS})
foreach(name job journal)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE guideway_fuzz_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
