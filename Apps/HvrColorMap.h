// Compatibility header for code written before the presets were split by what they hold:
// include HvrCameraPresets.h, HvrTransferFunctionPresets.h or HvrParaViewColorMap.h instead.
#ifndef HvrColorMap_h
#define HvrColorMap_h

#include "HvrCameraPresets.h"
#include "HvrParaViewColorMap.h"
#include "HvrTransferFunctionPresets.h"

#endif
