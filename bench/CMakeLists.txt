find_package(benchmark REQUIRED)

# Every bench/bench_<name>.cpp becomes an executable linked with all stages that exist.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  foreach(stage IN LISTS ARTICULATE_STAGES)
    if(TARGET articulate_${stage})
      target_link_libraries(${name} PRIVATE articulate_${stage})
    endif()
  endforeach()
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  # Benchmarks reuse the tests' synthetic-data headers (tests/<stage>/*.hpp).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  articulate_set_warnings(${name})
endforeach()
