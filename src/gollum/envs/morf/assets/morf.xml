<mujoco model="morf">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast" cone="elliptic" impratio="10"
          tolerance="1e-6"/>
  <visual><global offwidth="640" offheight="480"/><quality shadowsize="1024"/></visual>
  <default>
    <default class="xm430">
      <joint damping="0.8512" armature="0.01"
             frictionloss="0.02"/>
      <position kp="20.0" kv="0.2" forcerange="-4.1 4.1"/>
    </default>
    <default class="robot"><geom contype="2" conaffinity="0" condim="3" friction="1 0.02 0.001"/></default>
    <default class="visual"><geom contype="0" conaffinity="0" group="1" mass="0"/></default>
    <default class="ground"><geom contype="1" conaffinity="2" condim="3" priority="2"/></default>
  </default>
  <asset><texture name="ground" type="2d" builtin="flat" width="280" height="140" rgb1=".5 .5 .5"/><material name="ground" texture="ground" texrepeat="1 1"/><hfield name="relief" nrow="140" ncol="280" size="1.4 0.7 0.01 0.02"/></asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 3" dir="0.3 0.3 -1" diffuse=".8 .8 .8"/>
  <body name="ground_frame">
    <geom name="ground_plane" type="plane" size="1.4 0.7 0.05" pos="0.8 0 0" material="ground" class="ground"/>
    <geom name="ground_soft" type="plane" size="1.4 0.7 0.05" pos="0.8 0 0" material="ground" class="ground"/>
    <geom name="ground_hfield" type="hfield" hfield="relief" pos="0.8 0 0" material="ground" class="ground"/>
    <geom name="outer" type="plane" size="0 0 0.05" pos="0 0 -0.02" class="ground" rgba=".45 .45 .45 1"/>
    <site name="ground_origin"/>
  </body>
  <body name="trunk" pos="0 0 0.105">
    <freejoint name="root"/>
    <inertial pos="0.008 0 0.004" mass="3.2437" diaginertia="0.00548077 0.0256523 0.028484"/>
    <geom class="robot" name="trunk_rear" type="box" size="0.14925 0.062 0.0345" pos="-0.049 0 -0.005"
          rgba=".85 .85 .85 1"/>
    <geom class="robot" name="trunk_front" type="box" size="0.05 0.062 0.03925" pos="0.148 0 0"
          rgba=".85 .85 .85 1"/>
    <geom class="visual" name="payload" type="box" size="0.05 0.045 0.02" pos="0 0 0.054"
          rgba=".2 .3 .6 1"/>
    <geom class="visual" type="box" size="0.017 0.023 0.014" pos="0.159 0.0979 -0.0095" rgba=".15 .15 .15 1"/><geom class="visual" type="box" size="0.017 0.023 0.014" pos="0.015 0.0979 -0.0095" rgba=".15 .15 .15 1"/><geom class="visual" type="box" size="0.017 0.023 0.014" pos="-0.129 0.0979 -0.0095" rgba=".15 .15 .15 1"/><geom class="visual" type="box" size="0.017 0.023 0.014" pos="0.159 -0.0979 -0.0095" rgba=".15 .15 .15 1"/><geom class="visual" type="box" size="0.017 0.023 0.014" pos="0.015 -0.0979 -0.0095" rgba=".15 .15 .15 1"/><geom class="visual" type="box" size="0.017 0.023 0.014" pos="-0.129 -0.0979 -0.0095" rgba=".15 .15 .15 1"/>
    <camera name="track" mode="trackcom" pos="0.25 -0.85 0.45" xyaxes="1 0.2 0 -0.1 0.45 1"/>
    <site name="imu" pos="-0.042 -0.001 0.0075"/>
    
    <body name="LF_coxa" pos="0.159 0.0979 -0.0095">
      <joint name="LF_TC" class="xm430" axis="0 0 1"/>
      <inertial pos="0.0002 0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="LF_femur" pos="0 0.0398 -0.017">
        <joint name="LF_CF" class="xm430" axis="1 0 0"/>
        <inertial pos="0.0001 0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="LF_tibia" pos="0.002 0.0204 0.067">
          <joint name="LF_FT" class="xm430" axis="-1 0 0"/>
          <inertial pos="-0.0019 0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="LF_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="LF_tip" type="sphere" size="0.00935"
                pos="-0.0019 0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="LF_foot" pos="-0.0019 0.0305 -0.1113"/>
        </body>
      </body>
    </body>
    <body name="LM_coxa" pos="0.015 0.0979 -0.0095">
      <joint name="LM_TC" class="xm430" axis="0 0 1"/>
      <inertial pos="0.0002 0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="LM_femur" pos="0 0.0398 -0.017">
        <joint name="LM_CF" class="xm430" axis="1 0 0"/>
        <inertial pos="0.0001 0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="LM_tibia" pos="0.002 0.0204 0.067">
          <joint name="LM_FT" class="xm430" axis="-1 0 0"/>
          <inertial pos="-0.0019 0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="LM_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="LM_tip" type="sphere" size="0.00935"
                pos="-0.0019 0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="LM_foot" pos="-0.0019 0.0305 -0.1113"/>
        </body>
      </body>
    </body>
    <body name="LH_coxa" pos="-0.129 0.0979 -0.0095">
      <joint name="LH_TC" class="xm430" axis="0 0 1"/>
      <inertial pos="0.0002 0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="LH_femur" pos="0 0.0398 -0.017">
        <joint name="LH_CF" class="xm430" axis="1 0 0"/>
        <inertial pos="0.0001 0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="LH_tibia" pos="0.002 0.0204 0.067">
          <joint name="LH_FT" class="xm430" axis="-1 0 0"/>
          <inertial pos="-0.0019 0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="LH_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="LH_tip" type="sphere" size="0.00935"
                pos="-0.0019 0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="LH_foot" pos="-0.0019 0.0305 -0.1113"/>
        </body>
      </body>
    </body>
    <body name="RF_coxa" pos="0.159 -0.0979 -0.0095">
      <joint name="RF_TC" class="xm430" axis="0 0 -1"/>
      <inertial pos="0.0002 -0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 -0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="RF_femur" pos="0 -0.0398 -0.017">
        <joint name="RF_CF" class="xm430" axis="-1 0 0"/>
        <inertial pos="0.0001 -0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 -0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="RF_tibia" pos="0.002 -0.0204 0.067">
          <joint name="RF_FT" class="xm430" axis="1 0 0"/>
          <inertial pos="-0.0019 -0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="RF_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 -0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="RF_tip" type="sphere" size="0.00935"
                pos="-0.0019 -0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="RF_foot" pos="-0.0019 -0.0305 -0.1113"/>
        </body>
      </body>
    </body>
    <body name="RM_coxa" pos="0.015 -0.0979 -0.0095">
      <joint name="RM_TC" class="xm430" axis="0 0 -1"/>
      <inertial pos="0.0002 -0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 -0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="RM_femur" pos="0 -0.0398 -0.017">
        <joint name="RM_CF" class="xm430" axis="-1 0 0"/>
        <inertial pos="0.0001 -0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 -0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="RM_tibia" pos="0.002 -0.0204 0.067">
          <joint name="RM_FT" class="xm430" axis="1 0 0"/>
          <inertial pos="-0.0019 -0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="RM_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 -0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="RM_tip" type="sphere" size="0.00935"
                pos="-0.0019 -0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="RM_foot" pos="-0.0019 -0.0305 -0.1113"/>
        </body>
      </body>
    </body>
    <body name="RH_coxa" pos="-0.129 -0.0979 -0.0095">
      <joint name="RH_TC" class="xm430" axis="0 0 -1"/>
      <inertial pos="0.0002 -0.0374 -0.0068" mass="0.093"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="0 -0.0398 -0.017" rgba=".15 .15 .15 1"/>
      <body name="RH_femur" pos="0 -0.0398 -0.017">
        <joint name="RH_CF" class="xm430" axis="-1 0 0"/>
        <inertial pos="0.0001 -0.0066 0.0345" mass="0.018"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 0.002 -0.0204 0.067" rgba=".8 .8 .8 1"/>
        <body name="RH_tibia" pos="0.002 -0.0204 0.067">
          <joint name="RH_FT" class="xm430" axis="1 0 0"/>
          <inertial pos="-0.0019 -0.0134 -0.0356" mass="0.1317"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="RH_shank" type="capsule" size="0.012"
                fromto="0 0 0 -0.00152 -0.0244 -0.08904" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="RH_tip" type="sphere" size="0.00935"
                pos="-0.0019 -0.0305 -0.1113" rgba=".1 .1 .1 1"/>
          <site name="RH_foot" pos="-0.0019 -0.0305 -0.1113"/>
        </body>
      </body>
    </body>
  </body>
  </worldbody>
  <actuator><position name="LF_TC" joint="LF_TC" class="xm430" ctrlrange="-1.91986 0.383972"/><position name="LF_CF" joint="LF_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="LF_FT" joint="LF_FT" class="xm430" ctrlrange="-3.05433 0"/><position name="LM_TC" joint="LM_TC" class="xm430" ctrlrange="-0.383972 0.383972"/><position name="LM_CF" joint="LM_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="LM_FT" joint="LM_FT" class="xm430" ctrlrange="-3.05433 0"/><position name="LH_TC" joint="LH_TC" class="xm430" ctrlrange="-0.383972 1.91986"/><position name="LH_CF" joint="LH_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="LH_FT" joint="LH_FT" class="xm430" ctrlrange="-3.05433 0"/><position name="RF_TC" joint="RF_TC" class="xm430" ctrlrange="-1.91986 0.383972"/><position name="RF_CF" joint="RF_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="RF_FT" joint="RF_FT" class="xm430" ctrlrange="-3.05433 0"/><position name="RM_TC" joint="RM_TC" class="xm430" ctrlrange="-0.383972 0.383972"/><position name="RM_CF" joint="RM_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="RM_FT" joint="RM_FT" class="xm430" ctrlrange="-3.05433 0"/><position name="RH_TC" joint="RH_TC" class="xm430" ctrlrange="-0.383972 1.91986"/><position name="RH_CF" joint="RH_CF" class="xm430" ctrlrange="-3.1067 0.209428"/><position name="RH_FT" joint="RH_FT" class="xm430" ctrlrange="-3.05433 0"/><damper name="LF_drag_x" site="LF_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="LF_drag_y" site="LF_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="LF_drag_z" site="LF_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/><damper name="LM_drag_x" site="LM_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="LM_drag_y" site="LM_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="LM_drag_z" site="LM_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/><damper name="LH_drag_x" site="LH_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="LH_drag_y" site="LH_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="LH_drag_z" site="LH_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/><damper name="RF_drag_x" site="RF_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="RF_drag_y" site="RF_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="RF_drag_z" site="RF_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/><damper name="RM_drag_x" site="RM_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="RM_drag_y" site="RM_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="RM_drag_z" site="RM_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/><damper name="RH_drag_x" site="RH_foot" refsite="ground_origin" kv="1" gear="1 0 0 0 0 0" ctrlrange="0 100000"/><damper name="RH_drag_y" site="RH_foot" refsite="ground_origin" kv="1" gear="0 1 0 0 0 0" ctrlrange="0 100000"/><damper name="RH_drag_z" site="RH_foot" refsite="ground_origin" kv="1" gear="0 0 1 0 0 0" ctrlrange="0 100000"/></actuator>
  <equality><joint name="freeze_LF_TC" joint1="LF_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LF_CF" joint1="LF_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LF_FT" joint1="LF_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LM_TC" joint1="LM_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LM_CF" joint1="LM_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LM_FT" joint1="LM_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LH_TC" joint1="LH_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LH_CF" joint1="LH_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_LH_FT" joint1="LH_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RF_TC" joint1="RF_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RF_CF" joint1="RF_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RF_FT" joint1="RF_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RM_TC" joint1="RM_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RM_CF" joint1="RM_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RM_FT" joint1="RM_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RH_TC" joint1="RH_TC" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RH_CF" joint1="RH_CF" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/><joint name="freeze_RH_FT" joint1="RH_FT" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/></equality>
</mujoco>