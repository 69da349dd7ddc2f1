add_executable(rpr rpr.cpp)
target_link_libraries(rpr PRIVATE rpr_app)
rpr_apply_common(rpr)
install(TARGETS rpr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
