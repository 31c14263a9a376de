find_package(CLI11 REQUIRED CONFIG)

# The subcommands' implementations (apps/commands/*.cpp) know nothing of CLI11: the option
# structs are filled in apps/articulate.cpp, the only translation unit that includes CLI11
# (it costs several seconds of compile time per TU).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(articulate_commands STATIC ${command_sources})
target_include_directories(articulate_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
foreach(stage IN LISTS ARTICULATE_STAGES)
  if(TARGET articulate_${stage})
    target_link_libraries(articulate_commands PUBLIC articulate_${stage})
  endif()
endforeach()
articulate_set_warnings(articulate_commands)

add_executable(articulate articulate.cpp)
target_link_libraries(articulate PRIVATE articulate_commands CLI11::CLI11)
target_compile_definitions(articulate PRIVATE ARTICULATE_VERSION="${PROJECT_VERSION}")
articulate_set_warnings(articulate)
