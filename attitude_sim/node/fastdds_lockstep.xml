<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profile of the attitude_sim lockstep (attitude_sim.node.fastdds.use_lockstep_profile).

  A reliable writer asks its readers for acknowledgements on its heartbeat, 3 s apart by
  default: Publisher.wait_for_all_acked waited that long. Heartbeats 0.2 ms apart (sent only
  while a sample is unacknowledged) and readers that answer a heartbeat at once
  (heartbeatResponseDelay 0, default 5 ms) acknowledge a sample in ~0.3 ms between processes.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <publisher profile_name="attitude_sim_publisher" is_default_profile="true">
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>200000</nanosec>
      </heartbeatPeriod>
    </times>
  </publisher>
  <subscriber profile_name="attitude_sim_subscriber" is_default_profile="true">
    <times>
      <heartbeatResponseDelay>
        <sec>0</sec>
        <nanosec>0</nanosec>
      </heartbeatResponseDelay>
    </times>
  </subscriber>
</profiles>
