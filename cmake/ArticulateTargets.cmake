# articulate_add_stage(NAME DEPS <targets...>)
# Builds src/<NAME>/*.cpp into the static library articulate_<NAME> (alias articulate::<NAME>)
# with the public headers in include/articulate/<NAME>/.
function(articulate_add_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(articulate_${name} STATIC ${sources})
  add_library(articulate::${name} ALIAS articulate_${name})
  target_include_directories(articulate_${name} PUBLIC
                             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(articulate_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_features(articulate_${name} PUBLIC cxx_std_20)
  articulate_set_warnings(articulate_${name})
endfunction()

# articulate_add_test(NAME SOURCES <files...> DEPS <targets...>)
function(articulate_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} articulate_test_common GTest::gtest_main)
  articulate_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "ARTICULATE_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()
