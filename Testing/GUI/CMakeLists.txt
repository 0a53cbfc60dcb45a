# GUI tests of the "Hybrid Volume" representation (the ParaView desktop application).
