<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Discovery Server client: for networks without multicast (and without shared
  memory). Participants do not announce themselves by multicast (SPDP); each
  one registers with a Fast DDS Discovery Server at a known unicast address
  and learns its peers from it; data then flows peer to peer over UDPv4
  unicast. Transports and endpoint QoS as udp_only.xml (UDPv4 only, no SHM,
  no data-sharing).

  Start the server (package fastdds-tools) on a host every node can reach:

    fastdds discovery -i 0 -l SERVER_IP -p 11811

  and point the RemoteServer locator below at SERVER_IP:11811 (127.0.0.1 as
  shipped: a server on the same host). The prefix is the GUID prefix
  `fastdds discovery -i 0` uses (44.53.<id>.5f.45.50.52.4f.53.49.4d.41);
  with another -i change the third byte. For a deployment copy this file and
  edit the address, e.g.

    sed 's#<address>127.0.0.1</address>#<address>10.0.0.5</address>#' \
        config/qos/discovery_client.xml > discovery_client.xml

  (the deployment tests do the same with their namespace's address).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- As control_loop.xml (Fast DDS 2.9.1 liveliness deadlock workaround). -->
  <library_settings>
    <intraprocess_delivery>USER_DATA_ONLY</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>stiction_discovery_client_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="discovery_client_participant">
      <rtps>
        <name>stiction_discovery_client</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>stiction_discovery_client_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Same QoS as udp_only_writer (see control_loop.xml for the reasons). -->
    <data_writer profile_name="discovery_client_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>1000000</nanosec>
          </max_blocking_time>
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
        <!-- No shared memory on this host: never try data-sharing. -->
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Fast repair of a lost UDP packet (see control_loop.xml). -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>

    <!-- Same QoS as udp_only_reader. -->
    <data_reader profile_name="discovery_client_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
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
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
