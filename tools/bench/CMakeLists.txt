# benchmark drivers
