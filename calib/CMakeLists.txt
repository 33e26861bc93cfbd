# dem::calib — see issue 4
