<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of attitude_sim's lockstep with a timer FSW: /clock is published only once
  every reader has acknowledged the sample, and Fast DDS acknowledges reliable samples on its
  writer's heartbeat (3 s by default) answered after the reader's response delay (5 ms by
  default). This profile makes both short. It applies to the processes that load it (through
  FASTRTPS_DEFAULT_PROFILES_FILE): the simulator, the replay, and FSW processes started by
  attitude_sim.testing or the demo; an FSW process without it still works, each period then
  taking the reader's 5 ms response delay.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <publisher profile_name="attitude_sim_publisher" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>200000</nanosec></heartbeatPeriod>
    </times>
  </publisher>
  <subscriber profile_name="attitude_sim_subscriber" is_default_profile="true">
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
  </subscriber>
</profiles>
