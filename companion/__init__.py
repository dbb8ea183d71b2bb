"""The companion service: frames in, detector in a worker thread, bearings and alerts out over MAVLink."""
