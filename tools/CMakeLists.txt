add_executable(dmc-model dmc_model.cpp)
target_link_libraries(dmc-model PRIVATE dmc dmc_urdf dmc_sim dmc_warnings)
install(TARGETS dmc-model RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
