/*
 * vehicle_set.h -- what a vehicle set file holds.
 *
 * A vehicle set is a Lua file that returns a table of vehicle fields
 * (params_fields), as `vehicle = require "vehicles.NAME"` or the shorthand
 * `vehicle = "NAME"` in a scenario uses it.  A set made by `cablab
 * calibrate` also holds VEHICLE_SET_META = {...}: how it was fitted.
 */
#ifndef CABLAB_VEHICLE_SET_H
#define CABLAB_VEHICLE_SET_H

#define VEHICLE_SET_META "calibration"

#endif
