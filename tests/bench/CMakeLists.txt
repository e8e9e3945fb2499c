# benchmark programs (print figures; never timed assertions)
