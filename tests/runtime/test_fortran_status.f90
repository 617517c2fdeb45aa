! The Fortran module's status constants carry the values of include/entrain/status.def: each
! constant's value gives back its own name from the C table, and the counts agree.
program test_fortran_status
  use, intrinsic :: iso_c_binding
  use entrain
  implicit none
  integer :: failures = 0, n
  type(entrain_error_t) :: err
  type(c_ptr) :: s
  real(c_double) :: ut

  call check(ENTRAIN_OK, "ENTRAIN_OK")
  call check(ENTRAIN_BAD_ELEMENTS, "ENTRAIN_BAD_ELEMENTS")
  call check(ENTRAIN_ERR_NULL_ARGUMENT, "ENTRAIN_ERR_NULL_ARGUMENT")
  call check(ENTRAIN_ERR_INVALID_ARGUMENT, "ENTRAIN_ERR_INVALID_ARGUMENT")
  call check(ENTRAIN_ERR_IO, "ENTRAIN_ERR_IO")
  call check(ENTRAIN_ERR_SYNTAX, "ENTRAIN_ERR_SYNTAX")
  call check(ENTRAIN_ERR_MISSING_FIELD, "ENTRAIN_ERR_MISSING_FIELD")
  call check(ENTRAIN_ERR_WRONG_TYPE, "ENTRAIN_ERR_WRONG_TYPE")
  call check(ENTRAIN_ERR_OUT_OF_RANGE, "ENTRAIN_ERR_OUT_OF_RANGE")
  call check(ENTRAIN_ERR_NOT_FINITE, "ENTRAIN_ERR_NOT_FINITE")
  call check(ENTRAIN_ERR_UNKNOWN_FORMAT, "ENTRAIN_ERR_UNKNOWN_FORMAT")
  call check(ENTRAIN_ERR_UNKNOWN_VERSION, "ENTRAIN_ERR_UNKNOWN_VERSION")
  call check(ENTRAIN_ERR_UNKNOWN_FIELD, "ENTRAIN_ERR_UNKNOWN_FIELD")
  call check(ENTRAIN_ERR_UNKNOWN_VALUE, "ENTRAIN_ERR_UNKNOWN_VALUE")
  call check(ENTRAIN_ERR_UNKNOWN_MATERIAL, "ENTRAIN_ERR_UNKNOWN_MATERIAL")
  call check(ENTRAIN_ERR_OUT_OF_MEMORY, "ENTRAIN_ERR_OUT_OF_MEMORY")
  call check(ENTRAIN_ERR_INTERNAL, "ENTRAIN_ERR_INTERNAL")
  ! Every C code has a Fortran constant: the first unknown code is the count.
  n = 0
  do while (entrain_status_name(int(n, c_int)) /= "unknown")
    n = n + 1
  end do
  if (n /= ENTRAIN_STATUS_COUNT) then
    print *, "C has", n, "status codes, the Fortran module", ENTRAIN_STATUS_COUNT
    failures = failures + 1
  end if
  ! A scheme error travels through the module with its pointer.
  if (entrain_scheme_load_buffer('{"format": "entrain-scheme", "version": 9}', s, err) &
      /= ENTRAIN_ERR_UNKNOWN_VERSION) failures = failures + 1
  if (index(entrain_error_message(err), "(at /version)") == 0) then
    print *, "message: ", entrain_error_message(err)
    failures = failures + 1
  end if
  if (entrain_scheme_load_default(s, err) /= ENTRAIN_OK) failures = failures + 1
  if (entrain_threshold(s, 0, 200.0e-6_c_double, ut, err) /= ENTRAIN_OK) failures = failures + 1
  if (abs(ut - 0.22851015478529613_c_double) > 1.0e-14_c_double) then
    print *, "threshold", ut
    failures = failures + 1
  end if
  call entrain_scheme_free(s)
  if (failures /= 0) then
    print *, failures, "failures"
    error stop 1
  end if
  print *, "Fortran status codes match status.def:", n

contains

  subroutine check(code, name)
    integer(c_int), intent(in) :: code
    character(len=*), intent(in) :: name
    if (entrain_status_name(code) /= name) then
      print *, "code", code, "is ", entrain_status_name(code), " in C, ", name, " in Fortran"
      failures = failures + 1
    end if
  end subroutine

end program
