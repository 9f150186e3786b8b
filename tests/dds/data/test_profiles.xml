<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Profiles used only by the tests. test_best_effort_writer is
  control_loop_writer with BEST_EFFORT reliability, so that a
  control_loop_reader (RELIABLE) refuses it for exactly one policy:
  RELIABILITY.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="test_best_effort_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No deadline, as control_loop_writer. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
          <!-- Must be below the lease: the default (3 s) is refused. -->
          <announcement_period>
            <sec>0</sec>
            <nanosec>20000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
    </data_writer>
  </profiles>
</dds>
