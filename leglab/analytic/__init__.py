"""The thesis's analytic models: spring-mass (ch. II), three-segment spring leg (ch. III), two-segment leg with
one Hill muscle (ch. IV).
"""
