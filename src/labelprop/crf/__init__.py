"""CRF inference: grid Potts models by alpha-expansion graph cuts (`potts`)."""

from labelprop.crf.potts import alpha_expansion, potts_energy

__all__ = ["alpha_expansion", "potts_energy"]
