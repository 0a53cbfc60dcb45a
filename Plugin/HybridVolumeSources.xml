<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="EnzoLikeSource" class="vtkEnzoLikeSource" label="Enzo-like Mesh">
      <Documentation
        long_help="Enzo-like cosmology test mesh: tetrahedra on a rectilinear grid refined where the density is high."
        short_help="Generated Enzo-like tetrahedral mesh.">
        A rectilinear grid of hexahedra with strongly varying cell widths (refined where a
        cosmology-like density is high), each split into 6 tetrahedra, with the point array
        "density". In parallel each rank generates only its own spatial block.
      </Documentation>
      <!-- An int property: ParaView 5.11's Properties panel shows no widget for IdType. -->
      <IntVectorProperty name="NumberOfCells" command="SetNumberOfCells"
        number_of_elements="1" default_values="1000000">
        <IntRangeDomain name="range" min="6" max="2000000000" />
        <Documentation>Approximate number of tetrahedra over all pieces.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="0">
        <Documentation>Seed of the random halo positions.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Bounds" command="SetBounds" number_of_elements="6"
        default_values="0 1 0 1 0 1">
        <Documentation>Extent of the mesh.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Hybrid Volume" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
