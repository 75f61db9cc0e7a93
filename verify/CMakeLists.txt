# smcsynth::verify — independent certificate checks, simulation, reports.
file(GLOB SMC_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smcsynth_verify STATIC ${SMC_VERIFY_SOURCES})
add_library(smcsynth::verify ALIAS smcsynth_verify)
set_target_properties(smcsynth_verify PROPERTIES EXPORT_NAME verify OUTPUT_NAME smcsynth_verify
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(smcsynth_verify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(NLopt REQUIRED)   # worst-case search (Debian libnlopt-dev)
find_package(Threads REQUIRED) # Monte Carlo campaigns on a thread pool
target_link_libraries(smcsynth_verify PUBLIC smcsynth::models smcsynth::runtime PRIVATE NLopt::nlopt Threads::Threads)
smcsynth_strict(smcsynth_verify)
