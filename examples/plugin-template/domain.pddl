; A domain for the template plugin (reach_plugin.cc): objects are positions on a line, in the order
; the problem declares them; an agent starts at the first and can grab what is within its reach.
(define (domain reach)
  (:requirements :strips :typing :semantic-attachments)
  (:types position)
  (:predicates (holding ?x - position))
  (:attached-predicates reach (within-reach ?x - position))
  (:attached-effects reach (move-toward ?x - position))
  (:action step
    :parameters (?x - position)
    :effect (move-toward ?x))
  (:action grab
    :parameters (?x - position)
    :precondition (within-reach ?x)
    :effect (holding ?x)))
