<?xml version="1.0" encoding="UTF-8"?>
<fmiTerminalsAndIcons fmiVersion="3.0">
  <Terminals>
    <Terminal name="measurements" matchingRule="plug" terminalKind="org.fmu-barrier-control.measurements" description="joint positions, velocities and armature currents (controller inputs)">
      <TerminalMemberVariable variableName="q" memberName="q" variableKind="signal"/>
      <TerminalMemberVariable variableName="qd" memberName="qd" variableKind="signal"/>
      <TerminalMemberVariable variableName="I" memberName="I" variableKind="signal"/>
    </Terminal>
    <Terminal name="voltages" matchingRule="plug" terminalKind="org.fmu-barrier-control.voltages" description="armature voltage commands (controller output)">
      <TerminalMemberVariable variableName="U" memberName="U" variableKind="signal"/>
    </Terminal>
  </Terminals>
</fmiTerminalsAndIcons>
