# skelfit for CMake users. The library alone by default; tools and tests are opt-in:
#     cmake -S . -B build/cmake -DSKELFIT_BUILD_TOOLS=ON -DSKELFIT_BUILD_TESTS=ON && cmake --build build/cmake
# Embedding: add_subdirectory(skelfit) or find_package(skelfit), then target_link_libraries(app skelfit::skelfit).
cmake_minimum_required(VERSION 3.16)
project(skelfit VERSION 0.1.0 LANGUAGES C CXX)

option(SKELFIT_BUILD_TOOLS "Build the skelfit CLI, skelfit_eval and skelfit_synth" OFF)
option(SKELFIT_BUILD_TESTS "Build the doctest suites and the C99 header check, register them with CTest" OFF)
option(SKELFIT_WERROR "Treat compiler warnings as errors" OFF)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
	set(skelfit_top_level ON)
else()
	set(skelfit_top_level OFF)
endif()
option(SKELFIT_INSTALL "Generate the install rules and the skelfitTargets export" ${skelfit_top_level})

include(CheckCXXCompilerFlag)
include(GNUInstallDirs)

# Warnings as in the Makefile, for every target built here.
function(skelfit_warnings target)
	if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
		target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${SKELFIT_WERROR}>:-Werror>)
	elseif(MSVC)
		target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${SKELFIT_WERROR}>:/WX>)
	endif()
endfunction()

# [SECTION] The library: static unless BUILD_SHARED_LIBS; only the C ABI is exported from a shared build.
add_library(skelfit skelfit_impl.cpp)
add_library(skelfit::skelfit ALIAS skelfit)
target_include_directories(skelfit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(skelfit PRIVATE cxx_std_17)
set_target_properties(skelfit PROPERTIES CXX_EXTENSIONS OFF VERSION ${PROJECT_VERSION}
                                         SOVERSION ${PROJECT_VERSION_MAJOR})
if(BUILD_SHARED_LIBS)
	target_compile_definitions(skelfit PRIVATE SKELFIT_SHARED_BUILD)
	set_target_properties(skelfit PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endif()
check_cxx_compiler_flag(-fno-exceptions skelfit_has_fno_exceptions)
check_cxx_compiler_flag(-fno-rtti skelfit_has_fno_rtti)
target_compile_options(skelfit PRIVATE $<$<BOOL:${skelfit_has_fno_exceptions}>:-fno-exceptions>
                                       $<$<BOOL:${skelfit_has_fno_rtti}>:-fno-rtti>)
skelfit_warnings(skelfit)
# The library needs the C runtime and libm only (no libstdc++: no exceptions, RTTI or operator new). A C++ link
# adds libm by itself, a C consumer's does not: passed on with the target (static: in the export's link interface).
if(UNIX)
	target_link_libraries(skelfit PRIVATE m)
endif()

# [SECTION] Tools (the CLI is also needed by the CLI tests).
if(SKELFIT_BUILD_TOOLS OR SKELFIT_BUILD_TESTS)
	add_executable(skelfit_cli examples/skelfit_cli.cpp)
	set_target_properties(skelfit_cli PROPERTIES OUTPUT_NAME skelfit)
	target_link_libraries(skelfit_cli PRIVATE skelfit::skelfit)
	target_compile_features(skelfit_cli PRIVATE cxx_std_17)
	skelfit_warnings(skelfit_cli)
endif()
if(SKELFIT_BUILD_TOOLS)
	add_executable(skelfit_eval examples/eval.cpp tests/synth.cpp)
	target_link_libraries(skelfit_eval PRIVATE skelfit::skelfit)
	add_executable(skelfit_synth tests/synth_main.cpp tests/synth.cpp)
	target_include_directories(skelfit_synth PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
	add_executable(skelfit_bench examples/bench.cpp tests/synth.cpp)
	target_link_libraries(skelfit_bench PRIVATE skelfit::skelfit)
	foreach(tool skelfit_eval skelfit_synth skelfit_bench)
		target_compile_features(${tool} PRIVATE cxx_std_17)
		skelfit_warnings(${tool})
	endforeach()
endif()

# [SECTION] Tests: doctest from its CMake package or else its header; run from the source dir (../shared/data).
if(SKELFIT_BUILD_TESTS)
	enable_testing()
	find_package(doctest CONFIG QUIET)
	if(NOT TARGET doctest::doctest)
		find_path(SKELFIT_DOCTEST_INCLUDE_DIR doctest/doctest.h)
		if(NOT SKELFIT_DOCTEST_INCLUDE_DIR)
			message(FATAL_ERROR "SKELFIT_BUILD_TESTS needs doctest (Debian: apt-get install doctest-dev)")
		endif()
		add_library(doctest::doctest INTERFACE IMPORTED)
		set_target_properties(doctest::doctest PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
		                                                  ${SKELFIT_DOCTEST_INCLUDE_DIR})
	endif()

	add_executable(skelfit_tests tests/test_main.cpp tests/test_api.cpp tests/test_obj.cpp tests/test_bvh.cpp tests/test_synth.cpp
	                             tests/test_prealign.cpp tests/test_corpus.cpp tests/test_cli.cpp tests/test_limbs.cpp tests/test_spine.cpp tests/test_adversarial.cpp tests/test_characters.cpp tests/test_adapt.cpp tests/synth.cpp)
	target_link_libraries(skelfit_tests PRIVATE skelfit::skelfit doctest::doctest)
	target_compile_definitions(skelfit_tests PRIVATE SKELFIT_TOOL="$<TARGET_FILE:skelfit_cli>")
	add_dependencies(skelfit_tests skelfit_cli)

	# One translation unit that #includes skelfit_impl.cpp, so it is not linked to the library.
	add_executable(skelfit_internal_tests tests/internal_tests.cpp tests/synth.cpp)
	target_include_directories(skelfit_internal_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
	target_link_libraries(skelfit_internal_tests PRIVATE doctest::doctest)

	foreach(suite skelfit_tests skelfit_internal_tests)
		target_compile_features(${suite} PRIVATE cxx_std_17)
		skelfit_warnings(${suite})
		add_test(NAME ${suite} COMMAND ${suite} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
	endforeach()

	# The header must compile as strict C99: an object library that is built with everything else.
	add_library(skelfit_c99_check OBJECT tests/c99_check.c)
	target_include_directories(skelfit_c99_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
	set_target_properties(skelfit_c99_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
	if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
		target_compile_options(skelfit_c99_check PRIVATE -pedantic -Wall -Wextra -Werror)
	endif()

	# The ctypes test needs the shared library and python3.
	find_package(Python3 COMPONENTS Interpreter QUIET)
	if(BUILD_SHARED_LIBS AND Python3_Interpreter_FOUND)
		add_test(NAME test_ctypes COMMAND Python3::Interpreter tests/test_ctypes.py $<TARGET_FILE:skelfit>
		         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
	endif()
endif()

# [SECTION] Install: the library, the header and a package config for find_package(skelfit).
if(SKELFIT_INSTALL)
	include(CMakePackageConfigHelpers)
	install(TARGETS skelfit EXPORT skelfitTargets
	        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
	        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
	        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
	        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
	install(FILES skelfit.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
	if(SKELFIT_BUILD_TOOLS)
		install(TARGETS skelfit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
	endif()
	set(skelfit_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/skelfit)
	install(EXPORT skelfitTargets NAMESPACE skelfit:: DESTINATION ${skelfit_cmake_dir})
	file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/skelfitConfig.cmake
	     "include(\"\${CMAKE_CURRENT_LIST_DIR}/skelfitTargets.cmake\")\n")
	write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/skelfitConfigVersion.cmake
	                                 COMPATIBILITY SameMinorVersion)
	install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skelfitConfig.cmake
	              ${CMAKE_CURRENT_BINARY_DIR}/skelfitConfigVersion.cmake
	        DESTINATION ${skelfit_cmake_dir})
endif()
