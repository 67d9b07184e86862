; Betty's meta-tool task: a short stick within reach is too short for the food but long enough to
; rake in a long stick from a cage; the long stick reaches the food.
(define (problem two-sticks)
  (:domain tool-use)
  (:objects short-stick long-stick - tool meat - food)
  (:init (beak-free)
         (in-reach short-stick)
         (long-enough short-stick long-stick)
         (long-enough long-stick meat)
         (long-enough long-stick long-stick))
  (:goal (eaten meat)))
