# The Simbody side: a URDF -> Simbody builder (the plant) and the Simbody cross-check of dmc's dynamics.
add_library(dmc_sim STATIC urdf_simbody.cpp state_map.cpp dynamics_check.cpp plant.cpp posture.cpp cosim.cpp)
target_include_directories(dmc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${Simbody_INCLUDE_DIR} PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dmc_sim PUBLIC dmc dmc_fw dmc_simbody_abi ${Simbody_LIBRARIES} PRIVATE urdfdom::urdfdom_model dmc_warnings)
