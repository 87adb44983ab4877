"""granwave_core: executable replication of Shrivastava (2018), *Towards Stochastic and
Deterministic Modeling of Mechanical Waves in Disordered Media* (PhD thesis, Univ. Twente)."""

__version__ = "0.1.0"
