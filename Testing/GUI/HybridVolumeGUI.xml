<?xml version="1.0" ?>
<!-- GUI test of the "Hybrid Volume" representation, played by the ParaView desktop application
     (run-hybrid-volume-gui-test.sh starts it). Widget events drive the GUI (menu, Apply,
     toolbar combo boxes, Color Map Editor); the Python shell events run the steps of
     hybrid_volume_gui_steps.py: state checks, fixed camera and colours, screenshots.
     pqcheck elements fail the test when a widget does not show what is expected.
     (No double hyphens inside XML comments: the file would not parse.) -->
<pqevents>
  <!-- Load the Python steps (path in $HYBRID_VOLUME_GUI_STEPS). -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="exec(open(__import__('os').environ['HYBRID_VOLUME_GUI_STEPS']).read())" />

  <!-- Sources > Hybrid Volume > Enzo-like Mesh. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Hybrid Volume" command="activate" arguments="EnzoLikeSource" />
  <!-- NumberOfCells = 20000: the property (an IdTypeVectorProperty) has no widget in
       ParaView 5.11's Properties panel, so the Python shell sets it before Apply. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="hvg_step('cells', 20000)" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Coloring combo box (Active Variable Controls toolbar): Solid Color first (after Apply
       the Surface representation already colors by "density"), so that choosing "density"
       below is a real change. (Solid Color while Hybrid Volume is shown draws nothing and
       no longer crashes ParaView: TestRepresentationProperties.py checks it in pvbatch.) -->
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="set_string" arguments="Solid Color" />
  <!-- Representation combo box (Representation toolbar). -->
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="set_string" arguments="Hybrid Volume" />
  <pqcheck object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" property="currentText" arguments="Hybrid Volume" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="hvg_step('representation')" />
  <!-- Coloring combo box: the point array "density". -->
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="set_string" arguments="density" />
  <pqcheck object="pqClientMainWindow/variableToolbar/displayColor/Variables" property="currentText" arguments="density" />

  <!-- Open the Color Map Editor (toolbar button) with its advanced properties, which include
       the opacity table: one row per control point, columns value and opacity. -->
  <pqevent object="pqClientMainWindow/variableToolbar/actionEditColorMap" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />

  <!-- Check the GUI state; fix view size, camera, background, colour map and a 3-point
       opacity function (peak 0.3); screenshot before.png. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="hvg_step('setup')" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <!-- The opacity table rereads the function only when the editor reports a change: press
       "Rescale to data range" (the function already spans the data range: nothing moves). -->
  <pqevent object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/ResetRangeToData" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/OpacityTable" property="modelRowCount" arguments="3" />

  <!-- The edit: opacity of the last control point (row 2, column 1) from 0.3 to 0.9; the
       Return key commits it (and closes the cell editor). -->
  <pqevent object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/OpacityTable" command="edit" arguments="2.1" />
  <pqevent object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/OpacityTable/qt_scrollarea_viewport/0QExpandingLineEdit0" command="set_string" arguments="0.9" />
  <pqevent object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/OpacityTable/qt_scrollarea_viewport/0QExpandingLineEdit0" command="keyEvent" arguments="6,16777220,0,,0,1" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="200" />
  <pqcheck object="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/OpacityTable" property="modelItemData" arguments="2.1,0.9" />

  <!-- Check the edited opacity function; screenshot after.png; write the marker. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="hvg_step('after')" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="hvg_step('finish')" />
</pqevents>
