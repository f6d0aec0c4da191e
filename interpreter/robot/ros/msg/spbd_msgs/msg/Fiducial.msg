# One fiducial seen by a fiducial finder (Stage's "fiducial" model).
int32 id        # the marker's id (a Stage model's fiducial_return); 0 when too far to read
float64 range   # metres from the robot's centre
float64 bearing # radians, counter-clockwise from the robot's heading
