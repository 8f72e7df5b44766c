# The paper reproduction (`sok3 paper`): the experiments of sections 4, 6 and 7, the report and
# its figures. An application on libsok3 and the demo scenes, linked into the sok3 command.
# GSL (optional, private to it) adds the odeiv2 peers of the work-precision figure (gsl_peers.c).
set(sources main.c fig12.c fig34.c wp.c table1.c sec7.c fig89.c plots.c report.c elliptic.c)
add_library(sok3_paper STATIC ${sources})
list(TRANSFORM sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(SOK3_PAPER_SOURCES ${sources} PARENT_SCOPE)  # for test_reproducible (-O0, without GSL)
target_include_directories(sok3_paper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sok3_paper PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(sok3_paper PUBLIC sok3_scenes sok3)
find_package(GSL QUIET)
if(GSL_FOUND)
  message(STATUS "sok3: GSL ${GSL_VERSION} found: sok3 paper measures the odeiv2 peers")
  target_sources(sok3_paper PRIVATE gsl_peers.c)
  target_compile_definitions(sok3_paper PRIVATE SOK3_HAVE_GSL)
  target_link_libraries(sok3_paper PRIVATE GSL::gsl)
  set_property(GLOBAL PROPERTY SOK3_PAPER_GSL ON)  # test_paper expects the peers' rows
endif()
