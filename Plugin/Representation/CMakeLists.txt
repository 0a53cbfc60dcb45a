# ParaView glue: the "Hybrid Volume" representation (a thin vtkPVDataRepresentation around
# vtkHybridUnstructuredVolumeMapper).
vtk_module_add_module(HybridVolume::Representation
  CLASSES vtkHybridVolumeRepresentation vtkHybridVolumeStatistics)
