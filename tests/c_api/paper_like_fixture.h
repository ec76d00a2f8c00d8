/* The paper_like scenario (host_sim/scenarios/paper_like.json) for the C API's tests, in C.
 * The C++ tests' copy is tests/paper_like_fixture.hpp; test_c_api.cpp checks that the two hold
 * the same numbers, bit for bit. */
#ifndef SIDESTEP_TEST_PAPER_LIKE_FIXTURE_H
#define SIDESTEP_TEST_PAPER_LIKE_FIXTURE_H

#define PAPER_LIKE_JOINTS 6
static const double paper_like_start[PAPER_LIKE_JOINTS] = {1.521, 0.227, 2.3258,
                                                           1.6777, -0.2054, 1.0823};
static const double paper_like_goal[PAPER_LIKE_JOINTS] = {-0.4935, -0.2382, 1.9635,
                                                          -1.6169, 0.3592, 1.3599};
static const double paper_like_duration = 15.0; /* s */
static const double paper_like_centre[3] = {0.1957, 0.1401, 0.5738}; /* the sphere, m */
static const double paper_like_radius = 0.0561;                      /* m */
/* The optimised path length the C++ tests and docs/design.md report (m), and its tolerance. */
static const double paper_like_optimised_length = 0.581498;
static const double paper_like_length_tolerance = 1e-6;

#endif
