bottom:
  law: café
