<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The control loop without the reliability protocol: best effort, keep-last 1,
  shared memory and data-sharing. Select it with
    --qos config/qos/control_loop_best_effort.xml --profile control_loop_best_effort
  Everything else is as in control_loop.xml (read that file for the why).

  Why it exists: measured with `stiction bench latency` on 2 cores, SCHED_FIFO,
  the lockstep round trip is median 44 us / 20 kHz with this profile against
  93 us / 9.9 kHz with the reliable control_loop profile: heartbeats and
  acknowledgements cost a second exchange per sample. On one host with
  data-sharing a sample is practically never lost, and lockstep survives a
  loss anyway: the joint resends a state that got no answer within 100 ms and
  the controller repeats its answer, so the run stays deterministic.

  What it costs: a RELIABLE reader cannot match a BEST_EFFORT writer, so the
  recorder (recorder.xml, reliable) does not see these topics; `stiction
  compare` builds its reports from the nodes' own records, so that is only a
  loss for ad-hoc recording. Real-time runs lose nothing they would keep: a
  late sample is stale anyway.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Process-wide, see control_loop.xml (Fast DDS 2.9.1 liveliness deadlock). -->
  <library_settings>
    <intraprocess_delivery>USER_DATA_ONLY</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>stiction_be_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>stiction_be_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="control_loop_best_effort_participant">
      <rtps>
        <name>stiction_control_loop_best_effort</name>
        <userTransports>
          <transport_id>stiction_be_shm</transport_id>
          <transport_id>stiction_be_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="control_loop_best_effort_writer">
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
        <!-- No deadline (infinite), as control_loop.xml: a finite one woke the
             event thread on every write and reception, and nothing acts on a miss
             (the safe state comes from the command timeout and the lease). -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>20000000</nanosec>
          </announcement_period>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="control_loop_best_effort_reader">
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
        <!-- No requested deadline, as control_loop.xml. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
