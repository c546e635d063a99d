<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UamController" guid="{6f2d8c41-93ae-4b7e-8d15-2ca0e7b4f961}" description="Adaptive INDI^2 + PD controller of the Navig8 tilt-rotor UAM (Park et al. 2024): position and attitude PIDs, incremental nonlinear dynamic inversion with an adaptive estimate of G^-1 (parameter law: fixed, the paper&apos;s Kalman filter, or the configuration-aware model law, the default); one controller sample per default step. Design notes: documentation/design.md" version="0.2.0" generationTool="uam-fmi 0.2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="UamController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad2/m">
      <BaseUnit m="-1" rad="2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events: initialization, termination, reset, discarded steps"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logCalls" description="A trace of every FMI function call"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="35.0" stepSize="0.002"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="sens.gyro.p" valueReference="0" description="Measured body rate (gyro), body FLU axes" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="sens.gyro.q" valueReference="1" description="Measured body rate (gyro), body FLU axes" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="sens.gyro.r" valueReference="2" description="Measured body rate (gyro), body FLU axes" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="sens.accel.x" valueReference="3" description="Measured specific force at the UAV CoM (accelerometer), body FLU axes" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="sens.accel.y" valueReference="4" description="Measured specific force at the UAV CoM (accelerometer), body FLU axes" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="sens.accel.z" valueReference="5" description="Measured specific force at the UAV CoM (accelerometer), body FLU axes" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="sens.omega1" valueReference="6" description="Measured propeller speed: omega1 left main, omega2 tail (signed), omega3 right main" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="sens.omega2" valueReference="7" description="Measured propeller speed: omega1 left main, omega2 tail (signed), omega3 right main" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="sens.omega3" valueReference="8" description="Measured propeller speed: omega1 left main, omega2 tail (signed), omega3 right main" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="sens.alpha1" valueReference="9" description="Measured main-propeller tilt about body y: alpha1 left, alpha3 right" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="sens.alpha3" valueReference="10" description="Measured main-propeller tilt about body y: alpha1 left, alpha3 right" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="sens.pE" valueReference="11" description="Measured UAV CoM position, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="sens.pN" valueReference="12" description="Measured UAV CoM position, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="sens.pU" valueReference="13" description="Measured UAV CoM position, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="sens.vE" valueReference="14" description="Measured UAV CoM velocity, world ENU" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="sens.vN" valueReference="15" description="Measured UAV CoM velocity, world ENU" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="sens.vU" valueReference="16" description="Measured UAV CoM velocity, world ENU" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="sens.phi" valueReference="17" description="Measured attitude, ZYX Euler angles (phi roll, theta pitch, psi yaw)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="sens.theta" valueReference="18" description="Measured attitude, ZYX Euler angles (phi roll, theta pitch, psi yaw)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="sens.psi" valueReference="19" description="Measured attitude, ZYX Euler angles (phi roll, theta pitch, psi yaw)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="sens.q1" valueReference="20" description="Measured arm joint angle (encoder), about body +y; used only by laws that know the arm" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="sens.q2" valueReference="21" description="Measured arm joint angle (encoder), about body +y; used only by laws that know the arm" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="sens.q3" valueReference="22" description="Measured arm joint angle (encoder), about body +y; used only by laws that know the arm" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="payload.attached" valueReference="23" description="Gripper state (from the scenario): the gripper holds something. Never its mass" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="ref.pE" valueReference="24" description="Position reference, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="ref.pN" valueReference="25" description="Position reference, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="ref.pU" valueReference="26" description="Position reference, world ENU" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="ref.theta" valueReference="27" description="Pitch command theta (negative = nose up)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="ref.psi" valueReference="28" description="Yaw command psi (any value, the error is wrapped; psi = 0 is nose East)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="ref.vE" valueReference="29" description="Reference velocity, world ENU (D-term reference if velocity_reference)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="ref.vN" valueReference="30" description="Reference velocity, world ENU (D-term reference if velocity_reference)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="ref.vU" valueReference="31" description="Reference velocity, world ENU (D-term reference if velocity_reference)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="ref.aE" valueReference="32" description="Reference acceleration, world ENU (used only if feed_forward)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="ref.aN" valueReference="33" description="Reference acceleration, world ENU (used only if feed_forward)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="ref.aU" valueReference="34" description="Reference acceleration, world ENU (used only if feed_forward)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="cmd.omega1" valueReference="35" description="Propeller speed command (eq. 9, clamped to range): omega1 left main, omega2 tail (signed), omega3 right main" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="cmd.omega2" valueReference="36" description="Propeller speed command (eq. 9, clamped to range): omega1 left main, omega2 tail (signed), omega3 right main" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="cmd.omega3" valueReference="37" description="Propeller speed command (eq. 9, clamped to range): omega1 left main, omega2 tail (signed), omega3 right main" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="cmd.alpha1" valueReference="38" description="Main-propeller tilt command (eq. 9, clamped to range): alpha1 left, alpha3 right" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="cmd.alpha3" valueReference="39" description="Main-propeller tilt command (eq. 9, clamped to range): alpha1 left, alpha3 right" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="ctrl.acc_cmd.dP" valueReference="40" description="INDI acceleration command Acc_cmd: body angular acceleration (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="ctrl.acc_cmd.dQ" valueReference="41" description="INDI acceleration command Acc_cmd: body angular acceleration (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="ctrl.acc_cmd.dR" valueReference="42" description="INDI acceleration command Acc_cmd: body angular acceleration (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="ctrl.acc_cmd.ax" valueReference="43" description="INDI acceleration command Acc_cmd: body angular acceleration (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="ctrl.acc_cmd.az" valueReference="44" description="INDI acceleration command Acc_cmd: body angular acceleration (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="ctrl.acc.dP" valueReference="45" description="Filtered measured acceleration Acc (0.1 s low-pass, INDI feedback): (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="ctrl.acc.dQ" valueReference="46" description="Filtered measured acceleration Acc (0.1 s low-pass, INDI feedback): (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="ctrl.acc.dR" valueReference="47" description="Filtered measured acceleration Acc (0.1 s low-pass, INDI feedback): (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="ctrl.acc.ax" valueReference="48" description="Filtered measured acceleration Acc (0.1 s low-pass, INDI feedback): (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="ctrl.acc.az" valueReference="49" description="Filtered measured acceleration Acc (0.1 s low-pass, INDI feedback): (dP, dQ, dR) or specific force (ax, az)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="ctrl.phi_cmd" valueReference="50" description="Roll command from the position loop (lateral motion by roll)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="ctrl.health" valueReference="51" description="Health bit set: 1 invalid input (NaN/inf: last command held, filters and law frozen), 2 actuator saturated, 4 roll limited, 8 adaptation active, 16 adaptation frozen, 32 Kalman update applied, 64 a weight (or the payload-mass estimate) on its bound, 128 joint encoders invalid (the model law keeps its estimate), 256 implausible input (finite but outside the plausibility limits; set with 1)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="ctrl.payload_mass_hat" valueReference="52" description="Payload mass estimated by the law (model law: weighted least squares on Newton&apos;s law of the whole system, projected onto [0, m_max]); 0 for laws that estimate none" causality="output" variability="continuous">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="ctrl.K11" valueReference="53" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="ctrl.K12" valueReference="54" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="ctrl.K13" valueReference="55" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="ctrl.K14" valueReference="56" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="ctrl.K15" valueReference="57" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="ctrl.K21" valueReference="58" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="ctrl.K22" valueReference="59" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="ctrl.K23" valueReference="60" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="ctrl.K24" valueReference="61" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="ctrl.K25" valueReference="62" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="ctrl.K34" valueReference="63" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="ctrl.K35" valueReference="64" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="ctrl.K44" valueReference="65" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="ctrl.K52" valueReference="66" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="ctrl.K54" valueReference="67" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="ctrl.K55" valueReference="68" description="Adaptive weight of the Kalman law (paper eq. 20-23), Ghat_inv = K_hat o G_ini_inv; 1 for the fixed law" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="ctrl.Ghat_inv_11" valueReference="69" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="ctrl.Ghat_inv_12" valueReference="70" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="ctrl.Ghat_inv_13" valueReference="71" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="ctrl.Ghat_inv_14" valueReference="72" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="ctrl.Ghat_inv_15" valueReference="73" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="ctrl.Ghat_inv_21" valueReference="74" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="ctrl.Ghat_inv_22" valueReference="75" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="ctrl.Ghat_inv_23" valueReference="76" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="ctrl.Ghat_inv_24" valueReference="77" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="ctrl.Ghat_inv_25" valueReference="78" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="ctrl.Ghat_inv_31" valueReference="79" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="ctrl.Ghat_inv_32" valueReference="80" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="ctrl.Ghat_inv_33" valueReference="81" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="ctrl.Ghat_inv_34" valueReference="82" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="ctrl.Ghat_inv_35" valueReference="83" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="ctrl.Ghat_inv_41" valueReference="84" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="ctrl.Ghat_inv_42" valueReference="85" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="ctrl.Ghat_inv_43" valueReference="86" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="ctrl.Ghat_inv_44" valueReference="87" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="ctrl.Ghat_inv_45" valueReference="88" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="ctrl.Ghat_inv_51" valueReference="89" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="ctrl.Ghat_inv_52" valueReference="90" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="ctrl.Ghat_inv_53" valueReference="91" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="ctrl.Ghat_inv_54" valueReference="92" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="ctrl.Ghat_inv_55" valueReference="93" description="Element (row, column in the name) of the estimated control effectiveness inverse Ghat_inv (eq. 21) used for this command" causality="output" variability="continuous">
      <Real unit="rad2/m"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="law" valueReference="94" description="Adaptive law (LawKind codes): 0 fixed (traditional INDI, Ghat_inv = G_ini_inv), 1 kalman (the paper&apos;s Kalman filter, eqs. 20-23), 2 model (configuration-aware: Ghat of the arm locked at the measured joints sens.q1..q3 with the payload mass estimated, uses payload.attached; the default, it flies every scenario best), 3 rls (the 16 weights by recursive least squares with forgetting), 4 lms (the 16 weights by normalised LMS)" causality="parameter" variability="fixed">
      <Integer min="0" max="4" start="2"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="adaptive" valueReference="95" description="Deprecated alias of law: setting true sets law = 1 (kalman), false law = 0 (fixed); reads law != 0. Set law instead" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="adaptation_start" valueReference="96" description="Controller time at which adaptation starts, counted from the start of the simulation. Default 0 s (flies every scenario); the paper starts the Kalman law at 2 s in the step test (uam run&apos;s default there)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="kf_preset" valueReference="97" description="Kalman-law tuning: 0 default (U normalised by omega_hover^2, 10 Hz updates, Q 1e-4, R 1e-5), 1 the paper&apos;s raw values, 2 the adaptation.kalman section of params_json" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="feed_forward" valueReference="98" description="Add the reference acceleration ref.aE/aN/aU as feed-forward (false = the paper&apos;s setup)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="velocity_reference" valueReference="99" description="D term on (ref.v - sens.v) (true) or on -sens.v only (false)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="gravity" valueReference="100" description="Gravity the position loop compensates (hover specific force command)" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" max="30.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="params_json" valueReference="101" description="Optional ControllerParams as JSON (gains, limits, filters; missing fields keep their defaults). The named parameters above override the fields they name" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="sample_period" valueReference="102" description="Controller sample period T: every communication step must be a whole multiple of it" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="103"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
