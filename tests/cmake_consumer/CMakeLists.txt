# A consumer written in C only, as an engine's C module or a C tool would be: it builds the README's example
# (examples/minimal.c) against skelfit::skelfit, taken either way CMake users take it.
#     SKELFIT_CONSUMER_MODE=subdirectory: add_subdirectory(SKELFIT_SOURCE_DIR)
#     SKELFIT_CONSUMER_MODE=package:      find_package(skelfit) from an installed prefix (CMAKE_PREFIX_PATH)
# check.sh beside this file builds and runs both.
cmake_minimum_required(VERSION 3.16)
project(skelfit_c_consumer LANGUAGES C)

set(SKELFIT_CONSUMER_MODE "package" CACHE STRING "subdirectory or package")
set(SKELFIT_SOURCE_DIR "" CACHE PATH "the skelfit repository (for the example's source, and for add_subdirectory)")
if(SKELFIT_CONSUMER_MODE STREQUAL "subdirectory")
	add_subdirectory(${SKELFIT_SOURCE_DIR} skelfit)
else()
	find_package(skelfit 0.1 REQUIRED)
endif()

add_executable(minimal ${SKELFIT_SOURCE_DIR}/examples/minimal.c)
set_target_properties(minimal PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(minimal PRIVATE skelfit::skelfit)
