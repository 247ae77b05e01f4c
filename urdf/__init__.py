"""Data only: the Nao V5 description ``nao_v5.urdf``, shipped inside the wheel.

Use :func:`nao_kin.default_urdf_path` to locate it.
"""
