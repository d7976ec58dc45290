# Regenerates ${CMAKE_BINARY_DIR}/generated/smoothsim/git_revision.hpp at every build, touching it
# only when the revision changed, so `smoothsim --version` always names the built commit.
set(SMOOTHSIM_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(smoothsim_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${SMOOTHSIM_GENERATED_DIR}/smoothsim/git_revision.hpp
          -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteGitRevision.cmake
  BYPRODUCTS ${SMOOTHSIM_GENERATED_DIR}/smoothsim/git_revision.hpp
  COMMENT "Recording git revision")
