"""conveying"""
