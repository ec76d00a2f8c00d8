/* The C consumer: the C API plans one motion past a sphere; the version matches the package. */
#include <stdio.h>
#include <string.h>

#include <sidestep.h>

static sidestep_planner planner;

int main(void) {
  const double start[6] = {1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823};
  const double goal[6] = {-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599};
  const double centre[3] = {0.1957, 0.1401, 0.5738};
  sidestep_settings settings;
  sidestep_statistics stats;
  sidestep_status s;
  if (strcmp(sidestep_version(), EXPECTED_VERSION) != 0) {
    printf("version %s, the package says %s\n", sidestep_version(), EXPECTED_VERSION);
    return 1;
  }
  sidestep_settings_default(&settings);
  settings.samples = 301;
  if (sidestep_planner_init(&planner) != SIDESTEP_OK ||
      sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, &settings) != SIDESTEP_OK ||
      sidestep_add_sphere(&planner, centre, 0.0561) != SIDESTEP_OK)
    return 1;
  s = sidestep_plan(&planner, start, goal, 6, 15.0);
  if (sidestep_statistics_get(&planner, &stats) != SIDESTEP_OK) return 1;
  printf("consumer (C): sidestep %s, plan %s, %d window(s)\n", sidestep_version(),
         sidestep_status_string(s), stats.windows);
  return s == SIDESTEP_OK && stats.windows == 1 ? 0 : 1;
}
