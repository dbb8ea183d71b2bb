<?xml version="1.0"?>
<!-- below-horizon-saa: vision sense-and-avoid detections as a MAVLink 2 dialect.
     Message id 59800 lies in the unallocated range (all.xml: "next range to allocate 52100 - < 60000"),
     taken from its top end so that a future allocation from 52100 upwards does not collide.
     mavgen resolves <include> relative to this file: mavlink_bridge.dialect copies common.xml and its
     includes next to it before generating. -->
<mavlink>
  <include>common.xml</include>
  <version>1</version>
  <dialect>0</dialect>
  <enums>
    <enum name="SAA_DETECTION_FLAGS" bitmask="true">
      <description>Which fields of SAA_DETECTION hold a valid value.</description>
      <entry value="1" name="SAA_DETECTION_FLAGS_EARTH_FRAME_VALID">
        <description>azimuth and elevation (earth frame) are valid: the own-ship attitude was fresh.</description>
      </entry>
      <entry value="2" name="SAA_DETECTION_FLAGS_RANGE_VALID">
        <description>range and range_sigma are valid (from the apparent wingspan under assumed_span).</description>
      </entry>
      <entry value="4" name="SAA_DETECTION_FLAGS_TAU_VALID">
        <description>tau is valid: the angular size is growing.</description>
      </entry>
      <entry value="8" name="SAA_DETECTION_FLAGS_BEARING_RATE_VALID">
        <description>azimuth_rate and elevation_rate are valid.</description>
      </entry>
      <entry value="16" name="SAA_DETECTION_FLAGS_COLLISION_COURSE">
        <description>Constant bearing and growing angular size: the target is on a collision course.</description>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="59800" name="SAA_DETECTION">
      <description>One tracked aircraft seen by the companion's camera in one frame. Invalid fields (see flags) are NaN.</description>
      <field type="uint64_t" name="time_usec" units="us">Capture time of the frame (UNIX epoch).</field>
      <field type="uint16_t" name="track_id">Track id, stable over the track's life.</field>
      <field type="uint16_t" name="frames_in_track">Frames the track has been seen in.</field>
      <field type="uint8_t" name="flags" enum="SAA_DETECTION_FLAGS" display="bitmask">Which fields are valid.</field>
      <field type="uint8_t" name="confidence" units="%">Detector confidence.</field>
      <field type="float" name="azimuth_body" units="deg">Bearing in the body frame, clockwise from the nose, [0, 360).</field>
      <field type="float" name="elevation_body" units="deg">Elevation in the body frame, positive above the body x-y plane.</field>
      <field type="float" name="azimuth" units="deg">True bearing, clockwise from north, [0, 360); NaN unless EARTH_FRAME_VALID.</field>
      <field type="float" name="elevation" units="deg">Elevation above the local horizontal; NaN unless EARTH_FRAME_VALID.</field>
      <field type="float" name="angular_size" units="deg">Apparent angular size (wingspan) of the target.</field>
      <field type="float" name="range" units="m">Estimated range from angular size and assumed_span; NaN unless RANGE_VALID.</field>
      <field type="float" name="range_sigma" units="m">One-sigma uncertainty of range.</field>
      <field type="float" name="assumed_span" units="m">Wingspan assumed for the range estimate.</field>
      <field type="float" name="tau" units="s">Time to collision, angular size / its rate of growth; NaN unless TAU_VALID.</field>
      <field type="float" name="azimuth_rate" units="deg/s">Rate of change of the azimuth: the earth-frame (NED) azimuth where EARTH_FRAME_VALID is set, else the body azimuth.</field>
      <field type="float" name="elevation_rate" units="deg/s">Rate of change of the elevation: the earth-frame elevation where EARTH_FRAME_VALID is set, else the body elevation.</field>
    </message>
  </messages>
</mavlink>
