<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="HybridVolumeRepresentation"
                         class="vtkHybridVolumeRepresentation"
                         processes="client|renderserver|dataserver">
      <Documentation>
        Distributed hybrid ray casting of unstructured grids on the data's own decomposition:
        no redistribution, each rank renders its own piece collectively.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkUnstructuredGridBase" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any" />
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility"
                         default_values="1" number_of_elements="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <IntVectorProperty name="ForceUseCache" command="SetForceUseCache"
                         default_values="0" is_internal="1" number_of_elements="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <DoubleVectorProperty name="ForcedCacheKey" command="SetForcedCacheKey"
                            default_values="none" is_internal="1" number_of_elements="1">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" no_custom_default="1"
                            number_of_elements="5">
        <RepresentedArrayListDomain name="array_list" input_domain_name="input_array_any">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </RepresentedArrayListDomain>
      </StringVectorProperty>
      <ProxyProperty name="LookupTable" command="SetColor">
        <ProxyGroupDomain name="groups">
          <Group name="transfer_functions" />
        </ProxyGroupDomain>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacity">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance"
                            command="SetScalarOpacityUnitDistance"
                            default_values="1" number_of_elements="1">
        <BoundsDomain name="bounds" mode="approximate_cell_length">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Distance over which a constant opacity equals the opacity function's value (the
          same setting as the Volume representation's).
        </Documentation>
      </DoubleVectorProperty>
      <!-- Display settings of other representations that reach this one through the
           shared properties: Opacity (honoured), Specular and the Volume representation's
           separate opacity array (warned about once: not supported). -->
      <DoubleVectorProperty name="Opacity" command="SetOpacity"
                            default_values="1" number_of_elements="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Styling > Opacity: scales the opacity function (0.5: half the attenuation, as if
          the unit distance were doubled; 0: nothing is drawn).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular"
                            default_values="0" number_of_elements="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Lighting > Specular: Hybrid Volume does not shade; a value above 0 is warned about.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseSeparateOpacityArray" command="SetUseSeparateOpacityArray"
                         default_values="0" number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>
          The Volume representation's separate opacity array: not supported (warned about).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Position" command="SetPosition"
                            default_values="0 0 0" number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Scale" command="SetScale"
                            default_values="1 1 1" number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Orientation" command="SetOrientation"
                            default_values="0 0 0" number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" command="SetOrigin"
                            default_values="0 0 0" number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <IntVectorProperty name="Pickable" command="SetPickable"
                         default_values="1" number_of_elements="1">
        <BooleanDomain name="bool" />
        <Hints><NoDefault /></Hints>
      </IntVectorProperty>

      <!-- The renderer's own settings (exposed on the display with a Hybrid prefix). -->
      <IntVectorProperty name="HybridMode" command="SetMode" label="Mode"
                         default_values="1" number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Hybrid" value="1" />
          <Entry text="Object order" value="0" />
        </EnumerationDomain>
        <Documentation>
          Parallel only (several pvserver or pvbatch ranks; no effect on one process, where
          every cell is sampled where it is). Hybrid: small cells are sampled where they
          live, large cells are sent to the ranks owning the image tiles they cover. Object
          order: every cell is sampled on its own rank (the baseline).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridRedistribute" command="SetRedistribute"
                         label="Redistribute" default_values="1" number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Never" value="0" />
          <Entry text="When Unbalanced" value="1" />
          <Entry text="Always" value="2" />
        </EnumerationDomain>
        <Documentation>
          Parallel only (no effect on one process). Whether the pieces are moved before rendering. When
          Unbalanced: once the most cells on a rank exceed 1.5 times the mean (a single .vtu
          read by every rank leaves all its cells on rank 0), the cells are redistributed with
          VTK's vtkRedistributeDataSetFilter, once, and kept until the data changes. Always:
          whatever the counts. Never: every rank renders the piece it has. The picture is the
          same; the statistics' "redistribution" says what was done and its time.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridIntegration" command="SetIntegrationMode"
                         label="Integration" default_values="0" number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Sampled" value="0" />
          <Entry text="Exact" value="1" />
        </EnumerationDomain>
        <Documentation>
          Sampled: Samples Per Ray samples along every ray (the paper's method; more samples,
          more accuracy, more time). Exact: every piece of a ray through a cell is integrated
          in closed form (the transfer function's breakpoints split it), at the same cost
          whatever the samples per ray: the picture the sampled mode converges to.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridSamplesPerRay" command="SetSamplesPerRay"
                         label="Samples Per Ray" default_values="512" number_of_elements="1">
        <IntRangeDomain name="range" min="1" max="8192" />
        <Documentation>
          Samples along a ray crossing the whole visible depth of the mesh (still renders).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridAutomaticSamples" command="SetAutomaticSamples"
                         label="Automatic Samples Per Ray" default_values="0"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Still renders choose their samples per ray from the scene: three small pilot renders
          (exact, 64 and 256 samples, on one image block in 16) measure the error and its order,
          and the frame takes the fewest samples that meet Target Error (the choice is reused
          while the view, the data and the colour map stay the same). Samples Per Ray is then
          ignored; the statistics say which number was chosen. Off by default (the pilots cost
          a first frame up to several times a fixed-samples frame: docs/AUTO-SAMPLES.md).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HybridTargetError" command="SetTargetError"
                            label="Target Error (1/255)" default_values="0.5"
                            number_of_elements="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="64" />
        <Documentation>
          The largest colour or opacity error, in 8-bit steps, that Automatic Samples Per Ray
          allows in almost every pixel (97% of the pilot pixels), against the exact integration.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HybridInteractiveSamplesPerRay"
                         command="SetInteractiveSamplesPerRay"
                         label="Interactive Samples Per Ray" default_values="128"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="8192" />
        <Documentation>
          The most samples per ray of interactive renders (while rotating, panning or
          zooming). With Interactive Image Reduction they follow the image: Samples Per Ray
          divided by the reduction, within 16 and this. The still render when the
          interaction ends takes all of Samples Per Ray.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridInteractiveImageReduction"
                         command="SetInteractiveImageReduction"
                         label="Interactive Image Reduction" default_values="1"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>
          While interacting, render fewer rays (one per 2 x 2 pixels, 3 x 3, ...) with fewer
          samples each, chosen from the last frame's time so that a frame takes about the
          Interactive Frame Time, and stretch the image over the view; the still render when
          the interaction ends is full quality. Off: interactive renders are full resolution
          with Interactive Samples Per Ray.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HybridMaximumImageReduction"
                            command="SetMaximumImageReduction"
                            label="Maximum Image Reduction" default_values="8"
                            number_of_elements="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="64" />
        <Documentation>
          The coarsest interactive image: at most one ray per this many pixels across.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HybridInteractiveFrameTime"
                            command="SetInteractiveFrameTime"
                            label="Interactive Frame Time" default_values="0"
                            number_of_elements="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>
          Seconds an interactive frame should take (0: the view's interactive rate, 5
          frames a second, i.e. 0.2 s).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HybridAutomaticThreshold" command="SetAutomaticThreshold"
                         label="Automatic Cell Size Threshold" default_values="1"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Parallel only (no effect on one process). Choose the large-cell threshold of the
          Hybrid mode from a cost model each frame (object order unless the hybrid scheme is
          predicted clearly faster).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HybridCellSizeThreshold" command="SetCellSizeThreshold"
                            label="Cell Size Threshold" default_values="1000"
                            number_of_elements="1">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Parallel only (no effect on one process). In the Hybrid mode a cell is large (sent
          to the ranks owning its image tiles) when it covers more than this many estimated
          samples (0: every cell is large, pure image order).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="HybridAutomaticThreshold" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="HybridNumberOfThreads" command="SetNumberOfThreads"
                         label="Threads" default_values="0" number_of_elements="1">
        <IntRangeDomain name="range" min="0" max="1024" />
        <Documentation>Threads per rank (0: all available).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HybridLogStatistics" command="SetLogStatistics"
                         label="Log Statistics" default_values="0" number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Print each render's phase times, counters and per-rank load imbalance (rank 0).
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="HybridLastFrameStatistics"
                            command="GetLastFrameStatistics"
                            information_only="1" number_of_elements="1">
        <Documentation>Statistics of the last render as JSON (from rank 0).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="HybridLastFrameStatisticsTable"
                            command="GetLastFrameStatisticsTable"
                            information_only="1" number_of_elements="1">
        <Documentation>Statistics of the last render as a table (from rank 0).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="HybridLastFrameSummary" command="GetLastFrameSummary"
                            information_only="1" number_of_elements="1">
        <Documentation>
          The last render in one line: seconds, tetrahedra, samples, ranks, load imbalance
          (this process's renderer: in client-server mode read misc/HybridVolumeStatistics).
        </Documentation>
      </StringVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="HybridVolumeRepresentation" text="Hybrid Volume" />
      <SubProxy>
        <Proxy name="HybridVolumeRepresentation" proxygroup="representations"
               proxyname="HybridVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <!-- Opacity and Specular are the Surface representation's (Styling, Lighting). -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
                    <PropertyGroup label="Hybrid Volume">
            <Property name="HybridIntegration" />
            <Property name="HybridSamplesPerRay" />
            <Property name="HybridAutomaticSamples" />
            <Property name="HybridTargetError" />
            <Property name="HybridInteractiveSamplesPerRay" />
            <Property name="HybridInteractiveImageReduction" />
            <Property name="HybridMaximumImageReduction" />
            <Property name="HybridInteractiveFrameTime" />
            <Property name="HybridNumberOfThreads" />
            <Property name="ScalarOpacityUnitDistance"
                      exposed_name="HybridScalarOpacityUnitDistance" />
            <Property name="HybridLogStatistics" />
            <Property name="HybridLastFrameStatistics" />
            <Property name="HybridLastFrameStatisticsTable" />
            <Property name="HybridLastFrameSummary" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Hybrid Volume" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Hybrid Volume: Parallel (no effect on one process)">
            <Property name="HybridMode" />
            <Property name="HybridRedistribute" />
            <Property name="HybridAutomaticThreshold" />
            <Property name="HybridCellSizeThreshold" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Hybrid Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
  <ProxyGroup name="misc">
    <!-- Lives on the render server only, so its information properties are read from the
         server's rank 0 also in client-server mode (a representation's are read from its
         client-side object, which does not render there). -->
    <Proxy name="HybridVolumeStatistics" class="vtkHybridVolumeStatistics"
           processes="renderserver">
      <Documentation>
        Statistics of the last Hybrid Volume frame rendered: JSON, tables and a one-line
        summary. Every frame's phases are also in the timer log (Tools > Timer Log).
      </Documentation>
      <StringVectorProperty name="LastFrameStatistics" command="GetLastFrameStatistics"
                            information_only="1" number_of_elements="1" />
      <StringVectorProperty name="LastFrameStatisticsTable"
                            command="GetLastFrameStatisticsTable"
                            information_only="1" number_of_elements="1" />
      <StringVectorProperty name="LastFrameSummary" command="GetLastFrameSummary"
                            information_only="1" number_of_elements="1" />
    </Proxy>
  </ProxyGroup>
</ServerManagerConfiguration>
