# render/: camera model, strapdown->gimbal conversion, renderers, detector, oracle sensor.
# (Filled by the camera issue.)
