// (specification written below once the numbers are in)
#ifndef HvrExactIntegral_h
#define HvrExactIntegral_h

namespace hvr
{

struct PieceWeights
{
  double Transmittance = 1; ///< T = exp(-(a + b) / 2)
  double Opacity = 0;       ///< alpha = 1 - T
  double Back = 0;          ///< W1 = Psi - T, the weight of the back colour c1
};

struct PieceIntegral
{
  double Transmittance = 1;
  double Opacity = 0;
  double Color[3] = { 0, 0, 0 };
};

PieceWeights ComputePieceWeights(double a, double b);
double AverageTransmittance(double a, double b);
PieceIntegral IntegratePiece(double a, double b, const double c0[3], const double c1[3]);

double Erfcx(double x);
double Dawson(double x);

} // namespace hvr

#endif
