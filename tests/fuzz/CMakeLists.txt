# The scene parser under libFuzzer, address and undefined-behaviour sanitizers. A project of
# its own because it needs clang (libFuzzer) and only the parser's sources; toml++ is compiled
# in header-only mode so that its parsing code is instrumented and fuzzed too.
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz && tests/fuzz/run_fuzz.sh build/fuzz/fuzz_scene_parser 60
cmake_minimum_required(VERSION 3.25)
project(iksph_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz target needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(Eigen3 REQUIRED NO_MODULE)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(fuzz_scene_parser
  fuzz_scene_parser.cpp
  ${root}/engine/scene/toml_reader.cpp
  ${root}/engine/scene/scene_parser.cpp
  ${root}/engine/scene/scene_text.cpp
  ${root}/engine/scene/scene_writer.cpp
)
target_include_directories(fuzz_scene_parser PRIVATE ${root})
target_compile_options(fuzz_scene_parser PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_config.hpp)
target_compile_options(fuzz_scene_parser PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(fuzz_scene_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scene_parser PRIVATE Eigen3::Eigen)
