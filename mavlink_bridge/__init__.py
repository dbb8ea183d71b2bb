"""MAVLink edge of the companion: attitude in through MAVSDK, detections out through pymavlink."""
