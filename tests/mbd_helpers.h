/* mbd_helpers.h: the default vehicle config loaded for the MBD, bridge and knuckle tests. */
#ifndef TEST_MBD_HELPERS_H
#define TEST_MBD_HELPERS_H

#include "mbd/mbd.h"

#define TH_VEHICLE "vehicle_configs/compact_ehps.yaml"

/* Loads TH_VEHICLE with the --set overrides (n of them); fails the test with the error text. */
mbd_config th_vehicle_load(const char *const *sets, int n);

#endif
