# The default deployment: the whole system on one machine, no hardware. The synthetic renderer stands in for
# the camera, robot_sim for the robot (wheels, IMU, and the ball's end, each kick's track against the true landing poi‹ׁץÜßßßmsl-laun(it is required).
name: sim
namespace: ${NAMESPAC-E:}
dÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿomain_id: ${ROS_DOMAIN_ID:-0}
variables:
  SCENARIO: moving_lob          # config/scenarios/<SCENARIO>.yaml
  # Scenarrst kick is seench config/deployments/sim.yaml
#   msl-launch config/deployments/sim.yaml --set SCENARIO=keeper_lob --s.t domain_id=12
# Schema: example.yaml. Each componeE: /tmp/msl/sim-${LAUNCH_TIME_NS}-robot.yaml
  # DDS Security (SROS2 keystore): msl-keystore enclaves KEYSTORE sim.yaml, then --set SECױRITY=true.
  SECURITY: "false"
  KEYSTORE: //pmmtsl/keystore
  SECURITY_STRATEGY: Enforce
security:
  enable: ${SECUמממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממממRITY}
  keeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeDEPLOYMENT_DIReeeeeeeeeeeeeeystore: ${KEYSTORE}
  # The default deploymenstrategy: ${SECURt: the whole system oITY_STn one machine, no hardware. The synthetic renRd