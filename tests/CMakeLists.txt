find_package(GTest REQUIRED)
include(GoogleTest)

add_library(articulate_test_common STATIC common/test_support.cpp)
target_include_directories(articulate_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(articulate_test_common PUBLIC GTest::gtest)
target_compile_features(articulate_test_common PUBLIC cxx_std_20)
target_compile_definitions(articulate_test_common PRIVATE
    ARTICULATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARTICULATE_CLI_PATH="$<TARGET_FILE:articulate>")
articulate_set_warnings(articulate_test_common)

# Tests of a stage live in tests/<stage>/; the command-line tests in tests/apps/.
foreach(stage IN LISTS ARTICULATE_STAGES ITEMS apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
