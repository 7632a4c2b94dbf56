# The Simbody side: a URDF -> Simbody builder (the plant) and the Simbody cross-check of dmc's dynamics.
add_library(dmc_sim STATIC urdf_simbody.cpp state_map.cpp dynamics_check.cpp contact_force.cpp table_mesh.cpp plant_errors.cpp plant.cpp plant_implicit.cpp posture.cpp
                            cosim.cpp)
target_include_directories(dmc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${Simbody_INCLUDE_DIR} PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dmc_sim PUBLIC dmc dmc_urdf dmc_fw dmc_simbody_abi ${Simbody_LIBRARIES} PRIVATE urdfdom::urdfdom_model dmc_warnings)

add_library(dmc_cosim_lib STATIC scenario.cpp scenario_plant_errors.cpp run.cpp plan.cpp keyframes.cpp prepare.cpp simulation.cpp metrics.cpp
                                 recorder.cpp)
target_link_libraries(dmc_cosim_lib PUBLIC dmc_sim dmc_urdf PRIVATE yaml-cpp dmc_warnings)

add_executable(dmc-cosim dmc_cosim.cpp)
target_link_libraries(dmc-cosim PRIVATE dmc_cosim_lib dmc_warnings)
target_compile_definitions(dmc-cosim PRIVATE DMC_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/sitting.yaml")
install(TARGETS dmc-cosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The replay page (sim/replay.hpp): three.js from Debian's libjs-three and the page's own files, embedded in
# the library at build time so that the page is one self-contained file (no server, no network).
find_file(DMC_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(DMC_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
if(NOT DMC_THREE_JS OR NOT DMC_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/setup.sh)")
endif()
set(replay_dir ${CMAKE_CURRENT_SOURCE_DIR}/replay)
set(replay_assets pageTemplate=${replay_dir}/replay.html.in pageScript=${replay_dir}/replay.js
                  pageStyle=${replay_dir}/replay.css threeJs=${DMC_THREE_JS} orbitControlsJs=${DMC_ORBIT_CONTROLS_JS})
string(REPLACE ";" "|" replay_assets_arg "${replay_assets}")  # one argument through the custom command
set(replay_sources ${replay_dir}/replay.html.in ${replay_dir}/replay.js ${replay_dir}/replay.css ${DMC_THREE_JS}
                   ${DMC_ORBIT_CONTROLS_JS})
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp "-DASSETS=${replay_assets_arg}"
          -P ${replay_dir}/embed.cmake
  DEPENDS ${replay_sources} ${replay_dir}/embed.cmake
  COMMENT "Embedding the replay page's files" VERBATIM)
add_library(dmc_replay STATIC replay_data.cpp replay_page.cpp replay_visuals.cpp ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp)
target_include_directories(dmc_replay PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dmc_replay PUBLIC dmc_cosim_lib PRIVATE urdfdom::urdfdom_model dmc_warnings)
target_link_libraries(dmc-cosim PRIVATE dmc_replay)
